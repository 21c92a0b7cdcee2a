// SPDX-License-Identifier: GPL-3.0-or-later
// Skeleton benchmarks: the naive method on the 97K-face horse when ../shared is present (the
// issue's 0.5 s target on 2 cores) and on a procedural torus; a resolution x grid sweep like
// thesis Fig. 5.8; the silhouette renderer alone.
//   polyskel_bench_skeleton [--benchmark_filter=...]   (POLYSKEL_SHARED_DIR overrides the data path)

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "polyskel/io/read_mesh.h"
#include "polyskel/render/rasterizer.h"
#include "polyskel/skeleton/naive_skeleton.h"
#include "support/shapes.h"

using namespace polyskel;

namespace {

const TriMesh* horse() {
  static const TriMesh* mesh = [] () -> const TriMesh* {
    const char* env = std::getenv("POLYSKEL_SHARED_DIR");
    const std::filesystem::path path =
        std::filesystem::path(env ? env : POLYSKEL_BENCH_SHARED_DIR) / "data/skeleton/horse_cyberware.off";
    if (!std::filesystem::exists(path)) return nullptr;
    return new TriMesh(io::read_mesh(path));
  }();
  return mesh;
}

void report(benchmark::State& state, const skeleton::NaiveSkeletonResult& r) {
  const auto s = skeleton::compute_stats(r.graph);
  state.counters["nodes"] = s.nodes;
  state.counters["leaves"] = s.leaves;
  state.counters["joints"] = s.joints;
  state.counters["loops"] = s.loops;
  for (const auto& [stage, seconds] : r.times) state.counters[stage + "_ms"] = 1e3 * seconds;
}

void BM_Skeleton_NaiveHorse(benchmark::State& state) {
  const TriMesh* mesh = horse();
  if (!mesh) {
    state.SkipWithError("horse_cyberware.off not found (set POLYSKEL_SHARED_DIR)");
    return;
  }
  skeleton::NaiveSkeletonOptions o;
  o.resolution = static_cast<int>(state.range(0));
  o.grid = static_cast<int>(state.range(1));
  skeleton::NaiveSkeletonResult r;
  for (auto _ : state) r = skeleton::compute_naive_skeleton(*mesh, o);
  report(state, r);
}
// Default (512, 128) first, then the Fig. 5.8 sweep.
BENCHMARK(BM_Skeleton_NaiveHorse)
    ->Args({512, 128})
    ->ArgsProduct({{256, 512, 1024}, {64, 128, 256}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

void BM_Skeleton_NaiveTorus(benchmark::State& state) {
  const TriMesh mesh = test::torus(1.0, 0.3, static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 3);
  skeleton::NaiveSkeletonResult r;
  for (auto _ : state) r = skeleton::compute_naive_skeleton(mesh);
  report(state, r);
  state.counters["faces"] = mesh.n_faces();
}
BENCHMARK(BM_Skeleton_NaiveTorus)->Arg(96)->Arg(384)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Render_Silhouette(benchmark::State& state) {
  const TriMesh* mesh = horse();
  const TriMesh fallback = test::torus(1.0, 0.3, 384, 128);
  const TriMesh& m = mesh ? *mesh : fallback;
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixX3d V = m.V;
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  const Vec3 c = 0.5 * (V.colwise().maxCoeff() + V.colwise().minCoeff()).transpose();
  const render::OrthoCamera cam = render::look_along(Vec3(0.3, -0.2, -1), Vec3(0, 1, 0), c, diag / n, n, n);
  for (auto _ : state) benchmark::DoNotOptimize(render::render_silhouette(m, cam));
  state.counters["faces"] = m.n_faces();
}
BENCHMARK(BM_Render_Silhouette)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
