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

function addLayerToggle(node, visible) {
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
  document.getElementById('layers').appendChild(label);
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
    const table = document.createElement('table');
    for (const [key, value] of rows(reports[name], '', [], 0)) {
      const tr = table.insertRow();
      tr.insertCell().textContent = key;
      const td = tr.insertCell();
      td.textContent = formatValue(value);
      if (typeof value === 'number') td.className = 'num';
    }
    root.appendChild(table);
  }
}

function decorate(gltf) {
  gltf.scene.traverse((o) => {
    if (o.isPoints) {
      o.material.size = 6;
      o.material.sizeAttenuation = false;
    }
    if (o.isLineSegments) o.renderOrder = 2;
    if (o.isMesh && o.material.transparent) o.material.depthWrite = false;
  });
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
  decorate(gltf);
  scene.add(gltf.scene);
  const hidden = new Set(results.hidden || []);
  for (const node of gltf.scene.children) addLayerToggle(node, !hidden.has(node.userData.layer || node.name));
  frame(gltf.scene);
  status.textContent = `${gltf.scene.children.length} layers loaded`;
  status.dataset.state = 'loaded';
}

renderer.setAnimationLoop(() => renderer.render(scene, camera));
main().catch((error) => {
  status.textContent = 'error: ' + error;
  status.dataset.state = 'error';
});
