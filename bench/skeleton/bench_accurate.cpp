// SPDX-License-Identifier: GPL-3.0-or-later
// Accurate perceptual skeleton (thesis §5.2) vs CGAL's Mean_curvature_flow_skeletonization on
// tubes with a known axis (issue 5): torus, trefoil, helix, varying radius; coarse, fine,
// noisy. Prints time and centredness (skeleton -> true axis, % of the bounding-box diagonal)
// of both in one run (CPU seconds of the process, all threads: the machine is shared), and writes meshes, ground-truth axes (.gt.xyz) and skeletons to OUTDIR
// for /work/shared/tools/skel_eval.py.
//
// usage: polyskel_bench_accurate [OUTDIR] [--no-cgal] [--only NAME] [--variant coarse|fine|noisy] [--method accurate|naive]
//        [--resolution N] [--step DEG] [--sweep DEG] [--sequences K] [--no-stop] [--stop-block N] [--stop-fraction F] [--gap-length X]
//        [--smoothing N] [--threads N]

#include <fmt/format.h>

#include <ctime>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "polyskel/core/parallel.h"
#include "polyskel/core/timer.h"
#include "polyskel/io/write_mesh.h"
#include "polyskel/skeleton/perceptual_skeleton.h"
#include "polyskel/skeleton/skeleton_io.h"
#include "skeleton/tube_axes.h"

#ifdef POLYSKEL_HAVE_CGAL
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>
#endif

using namespace polyskel;

namespace {

struct Centredness {
  double mean = 0, max = 0;
};

Centredness centredness(const skeleton::SkeletonGraph& g, const test::AxisTube& s, double diag) {
  Centredness c;
  double total = 0, acc = 0;
  const double h = 0.002 * diag;
  for (const auto& e : g.edges) {
    const Vec3 a = g.node(e[0]), b = g.node(e[1]);
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / h)));
    for (int k = 0; k < n; ++k) {
      const double d = test::distance_to_axis(s, a + (b - a) * ((k + 0.5) / n), 1500);
      acc += d * len / n;
      total += len / n;
      c.max = std::max(c.max, d);
    }
    c.max = std::max({c.max, test::distance_to_axis(s, a, 1500), test::distance_to_axis(s, b, 1500)});
  }
  if (total > 0) c.mean = acc / total;
  c.mean /= diag;
  c.max /= diag;
  return c;
}

#ifdef POLYSKEL_HAVE_CGAL
skeleton::SkeletonGraph cgal_skeleton(const TriMesh& m) {
  using K = CGAL::Simple_cartesian<double>;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<Mesh>;
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vid;
  for (int v = 0; v < m.n_vertices(); ++v) vid.push_back(mesh.add_vertex(K::Point_3(m.V(v, 0), m.V(v, 1), m.V(v, 2))));
  for (int f = 0; f < m.n_faces(); ++f) mesh.add_face(vid[m.F(f, 0)], vid[m.F(f, 1)], vid[m.F(f, 2)]);
  Skeletonization::Skeleton sk;
  CGAL::extract_mean_curvature_flow_skeleton(mesh, sk);
  skeleton::SkeletonGraph g;
  const int n = static_cast<int>(boost::num_vertices(sk));
  g.nodes.resize(n, 3);
  g.radius = Eigen::VectorXd::Constant(n, -1.0);
  for (int i = 0; i < n; ++i) {
    const auto& p = sk[static_cast<std::size_t>(i)].point;
    g.nodes.row(i) << p.x(), p.y(), p.z();
  }
  for (auto [ei, ee] = boost::edges(sk); ei != ee; ++ei)
    g.edges.push_back({static_cast<int>(boost::source(*ei, sk)), static_cast<int>(boost::target(*ei, sk))});
  return g;
}
#endif

void write_gt(const std::filesystem::path& p, const test::AxisTube& s) {
  std::ofstream f(p);
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const Vec3 x = s.axis(static_cast<double>(i) / n);
    f << fmt::format("{:.9g} {:.9g} {:.9g}\n", x.x(), x.y(), x.z());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "bench_accurate_out";
  bool use_cgal = true;
  std::string only, method = "accurate";
  skeleton::AccurateSkeletonOptions acc;
  std::vector<std::string> variants{"coarse", "fine", "noisy"};
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--no-cgal")) use_cgal = false;
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--method") && i + 1 < argc) method = argv[++i];
    else if (!std::strcmp(argv[i], "--variant") && i + 1 < argc) variants = {argv[++i]};
    else if (!std::strcmp(argv[i], "--phi-merge") && i + 1 < argc) acc.phi_merge_px = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc) acc.resolution = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--sequences") && i + 1 < argc) acc.sequences = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--step") && i + 1 < argc) acc.step_deg = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-stop")) acc.stop_rule = false;
    else if (!std::strcmp(argv[i], "--gap-length") && i + 1 < argc) acc.gap_length = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--smoothing") && i + 1 < argc) acc.smoothing_iterations = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--stop-fraction") && i + 1 < argc) acc.stop_new_fraction = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--stop-block") && i + 1 < argc) acc.stop_block = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--sweep") && i + 1 < argc) acc.sweep_deg = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--smoothing-px") && i + 1 < argc) acc.symmetry.smoothing_px = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else out = argv[i];
  }
  const ThreadLimit limit(threads);  // 1: CPU time without the idle workers' spinning
  std::filesystem::create_directories(out);
  (void)use_cgal;
  fmt::print("{:<16} {:>6} | {:>8} {:>7} {:>7} {:>5} {:>4} {:>4} {:>5} | {:>8} {:>7} {:>7} {:>5} | {:>6}\n", "mesh", "faces",
             method + " cpu", "mean%", "max%", "loops", "comp", "leaf", "joint", "cgal cpu", "mean%", "max%", "loops", "ratio");
  for (const test::AxisTube& s : test::axis_tubes()) {
    if (!only.empty() && s.name.find(only) == std::string::npos) continue;
    for (const std::string& vname : variants) {
      const char* variant = vname.c_str();
      TriMesh m = test::axis_tube_mesh(s, std::strcmp(variant, "coarse") != 0);
      if (!std::strcmp(variant, "noisy")) m = test::with_normal_noise(m, 0.005, 7);
      const double diag = test::bbox_diagonal(m);
      const std::string name = s.name + "_" + variant;
      io::write_mesh(out / (name + ".obj"), m);
      write_gt(out / (name + ".gt.xyz"), s);

      skeleton::SkeletonOptions opt;
      opt.method = skeleton::parse_skeleton_method(method);
      opt.accurate = acc;
      Timer t;
      const std::clock_t c0 = std::clock();
      const skeleton::SkeletonResult r = skeleton::compute_skeleton(m, opt);
      const double ta = t.seconds();
      const double cpu_a = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      skeleton::write_skeleton(out / (name + "." + method + ".skel"), r.graph);
      const Centredness ca = centredness(r.graph, s, diag);
      std::string cg = fmt::format("{:>8} {:>7} {:>7} {:>5} | {:>6}", "-", "-", "-", "-", "-");
#ifdef POLYSKEL_HAVE_CGAL
      if (use_cgal) {
        Timer tc;
        const std::clock_t c1 = std::clock();
        const skeleton::SkeletonGraph g = cgal_skeleton(m);
        const double tcg_wall = tc.seconds();
        const double tcg = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
        skeleton::write_skeleton(out / (name + ".cgal.cg"), g);
        const Centredness cc = centredness(g, s, diag);
        cg = fmt::format("{:>8.3f} {:>7.3f} {:>7.3f} {:>5} | {:>6.1f}  (cgal wall {:.2f}s)", tcg, 100 * cc.mean, 100 * cc.max,
                         skeleton::compute_stats(g).loops, tcg / cpu_a, tcg_wall);
      }
#endif
      const auto& st = r.graph_stats;
      fmt::print("{:<16} {:>6} | {:>8.3f} {:>7.3f} {:>7.3f} {:>5} {:>4} {:>4} {:>5} | {}  (wall {:.2f}s)\n", name, m.n_faces(), cpu_a,
                 100 * ca.mean, 100 * ca.max, st.loops, st.components, st.leaves, st.joints, cg, ta);
      if (opt.method == skeleton::SkeletonMethod::Accurate) {
        const auto& a = r.accurate;
        std::string times;
        for (const auto& [stage, sec] : r.times) times += fmt::format(" {} {:.2f}s", stage, sec);
        fmt::print("    views {} sls {} unique {} free {} kept {} samples {} bundles {} cloud {} loops+ {} pruned {} bridges {} |{}\n",
                   a.views, a.symmetry_points, a.unique_points, a.occlusion_free_points, a.kept_points, a.row_samples, a.bundles, a.cloud_points,
                   a.loops_closed, a.pruned_branches, a.bridges, times);
      }
      std::fflush(stdout);
    }
  }
  return 0;
}
