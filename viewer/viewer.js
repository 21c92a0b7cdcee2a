// SPDX-License-Identifier: GPL-3.0-or-later
// The page of `polyskel view DIR`: the scene the server built from DIR's results
// (/scene.glb, one glTF node per layer), orbit controls, a toggle per layer, and the numbers of
// DIR's report.json files (/api/results). Everything is served by polyskel itself.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

const container = document.getElementById('view');
const status = document.getElementById('status');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setClearColor(0xffffff);
container.appendChild(renderer.domElement);

const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, 1, 0.001, 1000);
scene.add(new THREE.HemisphereLight(0xffffff, 0x808080, 1.6));
const headlight = new THREE.DirectionalLight(0xffffff, 1.8);
headlight.position.set(-0.35, 0.45, 1.0);
camera.add(headlight);
scene.add(camera);
const controls = new OrbitControls(camera, renderer.domElement);

function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

function frame(object) {
  const box = new THREE.Box3().setFromObject(object);
  if (box.isEmpty()) return;
  const center = box.getCenter(new THREE.Vector3());
  const radius = box.getSize(new THREE.Vector3()).length() / 2;
  const distance = radius / Math.sin((camera.fov * Math.PI) / 360);
  camera.position.copy(center).add(new THREE.Vector3(0.55, 0.45, 1.0).normalize().multiplyScalar(distance));
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  controls.target.copy(center);
  controls.update();
}

function addLayerToggle(node, visible, info) {
  const label = document.createElement('label');
  const box = document.createElement('input');
  box.type = 'checkbox';
  box.checked = visible;
  node.visible = visible;
  box.addEventListener('change', () => { node.visible = box.checked; });
  label.appendChild(box);
  const name = node.userData.layer || node.name;
  label.appendChild(document.createTextNode(' ' + name));
  label.dataset.layer = name;
  const layers = document.getElementById('layers');
  layers.appendChild(label);
  // The layer's own numbers (sizes, hex quality, skeleton radii), also without a report.json.
  if (info && Object.keys(info).length) {
    const table = numberTable(Object.entries(info));
    table.className = 'layer-info';
    layers.appendChild(table);
  }
}

// A two-column table of [name, value] rows, numbers right-aligned.
function numberTable(entries) {
  const table = document.createElement('table');
  for (const [key, value] of entries) {
    const tr = table.insertRow();
    tr.insertCell().textContent = key;
    const td = tr.insertCell();
    td.textContent = formatValue(value);
    if (typeof value === 'number') td.className = 'num';
  }
  return table;
}

function formatValue(v) {
  if (typeof v === 'number') return Number.isInteger(v) ? String(v) : v.toPrecision(4);
  if (typeof v === 'boolean') return v ? 'yes' : 'no';
  return String(v);
}

// Flattens a report to "a.b" rows of scalars (arrays and deeper objects are left out).
function rows(object, prefix, out, depth) {
  for (const [key, value] of Object.entries(object)) {
    const name = prefix ? prefix + '.' + key : key;
    if (value !== null && typeof value === 'object') {
      if (!Array.isArray(value) && depth < 2) rows(value, name, out, depth + 1);
    } else {
      out.push([name, value]);
    }
  }
  return out;
}

function showReports(reports) {
  const root = document.getElementById('reports');
  const names = Object.keys(reports);
  if (names.length === 0) root.textContent = 'no report.json in this folder';
  for (const name of names) {
    const h = document.createElement('h3');
    h.textContent = name;
    root.appendChild(h);
    root.appendChild(numberTable(rows(reports[name], '', [], 0)));
  }
}

// Skeleton nodes as spheres of node_scale x their maximal-ball radius (the glTF POINTS
// primitive carries the radii in _RADIUS, the node's extras the scale), as in the pictures;
// nodes of unknown radius, and tiny ones, get min_radius so that they stay visible.
function nodeSpheres(points, scale, minRadius) {
  const position = points.geometry.getAttribute('position');
  const radius = points.geometry.getAttribute('_radius');
  const spheres = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 16, 12),
    new THREE.MeshStandardMaterial({ color: points.material.color, roughness: 0.6, metalness: 0.0 }), position.count);
  const m = new THREE.Matrix4(), p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
  for (let i = 0; i < position.count; i++) {
    const r = Math.max(minRadius, radius ? scale * radius.getX(i) : 0);
    spheres.setMatrixAt(i, m.compose(p.fromBufferAttribute(position, i), q, s.set(r, r, r)));
  }
  spheres.name = 'nodes';
  return spheres;
}

function decorate(gltf) {
  const size = new THREE.Box3().setFromObject(gltf.scene).getSize(new THREE.Vector3()).length();
  const replaced = [];
  gltf.scene.traverse((o) => {
    if (o.isPoints) {
      let scale = 0.15, layer = o;
      while (layer && layer.userData.node_scale === undefined) layer = layer.parent;
      if (layer) scale = layer.userData.node_scale;
      replaced.push([o, nodeSpheres(o, scale, 0.002 * size)]);
    }
    if (o.isLineSegments) o.renderOrder = 2;
    if (o.isMesh && o.material.transparent) o.material.depthWrite = false;
  });
  for (const [points, spheres] of replaced) {
    points.parent.add(spheres);
    points.visible = false;
  }
  return replaced.length;
}

async function main() {
  const results = await (await fetch('api/results')).json();
  document.getElementById('folder').textContent = results.folder;
  showReports(results.reports);
  if (!results.layers.length) {
    status.textContent = 'nothing to show in this folder';
    status.dataset.state = 'empty';
    return;
  }
  const gltf = await new GLTFLoader().loadAsync('scene.glb');
  const skeletons = decorate(gltf);
  scene.add(gltf.scene);
  const hidden = new Set(results.hidden || []);
  const info = results.layer_info || {};
  for (const node of gltf.scene.children) {
    const name = node.userData.layer || node.name;
    addLayerToggle(node, !hidden.has(name), info[name]);
  }
  frame(gltf.scene);
  status.textContent = `${gltf.scene.children.length} layers loaded`;
  status.dataset.state = 'loaded';
  status.dataset.skeletons = String(skeletons);
}

renderer.setAnimationLoop(() => renderer.render(scene, camera));
main().catch((error) => {
  status.textContent = 'error: ' + error;
  status.dataset.state = 'error';
});
