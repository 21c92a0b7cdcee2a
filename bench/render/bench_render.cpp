// SPDX-License-Identifier: GPL-3.0-or-later
// Picture benchmarks (issue 7: a 100K-face mesh at 1024 x 1024 in under 0.3 s, with the
// default 2 x 2 supersampling; figures and profile in docs/render.md):
//   BM_Render_Shaded/threads   render_scene, one view, 1 sample per pixel, 1 or 2 threads
//   BM_Render_Picture/ss       render_picture as `polyskel render` draws it (ss x ss samples;
//                              /2 is the default picture, the target)
//   BM_Render_Png              PNG encoding of the 1024 x 1024 picture
//   BM_Render_Glb              glTF export of the mesh
// Input: a torus of 250 x 200 quads = 100,000 triangles (procedural, reproducible anywhere).
#include <benchmark/benchmark.h>

#include "polyskel/core/parallel.h"
#include "polyskel/render/gltf_export.h"
#include "polyskel/render/png_io.h"
#include "polyskel/render/result_picture.h"
#include "polyskel/render/shading.h"
#include "support/shapes.h"

namespace {

using namespace polyskel;

const TriMesh& torus_100k() {
  static const TriMesh mesh = test::torus(1.0, 0.35, 250, 200);
  return mesh;
}

render::Scene scene_100k() {
  render::Scene scene;
  render::MeshLayer layer;
  layer.mesh = torus_100k();
  scene.meshes.push_back(layer);
  return scene;
}

void BM_Render_Shaded(benchmark::State& state) {
  ThreadLimit limit(static_cast<int>(state.range(0)));
  const render::Scene scene = scene_100k();
  const render::OrthoCamera camera = render::view_camera("iso", render::scene_points(scene), 1024, 1024);
  for (auto _ : state) benchmark::DoNotOptimize(render::render_scene(scene, camera));
  state.counters["faces"] = torus_100k().n_faces();
}
BENCHMARK(BM_Render_Shaded)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Render_Picture(benchmark::State& state) {
  render::PictureContent content;
  content.surfaces.push_back({"torus", torus_100k(), std::nullopt, false});
  render::PictureOptions options;
  options.size = 1024;
  options.supersampling = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(render::render_picture(content, options));
}
BENCHMARK(BM_Render_Picture)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Render_Png(benchmark::State& state) {
  const render::Scene scene = scene_100k();
  const render::RgbImage image =
      render::render_scene(scene, render::view_camera("iso", render::scene_points(scene), 1024, 1024));
  for (auto _ : state) benchmark::DoNotOptimize(render::encode_png(image));
}
BENCHMARK(BM_Render_Png)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Render_Glb(benchmark::State& state) {
  const render::Scene scene = scene_100k();
  for (auto _ : state) benchmark::DoNotOptimize(render::encode_glb(scene));
}
BENCHMARK(BM_Render_Glb)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
