// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/skeleton_io.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "polyskel/core/error.h"

namespace polyskel::skeleton {
namespace {

namespace fs = std::filesystem;

SkeletonGraph sample_graph() {
  SkeletonGraph g;
  g.nodes.resize(5, 3);
  g.nodes << 0, 0, 0, 1.0 / 3.0, 0, 0, 2, 1e-7, 0, 2, 2, -3.25, 1e5, 0, 1;
  g.radius.resize(5);
  g.radius << 0.1, 0.2, 1.0 / 7.0, 0.4, 0.5;
  g.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 1}, {2, 4}};
  return canonical(g);
}

class SkeletonIo : public ::testing::Test {
 protected:
  fs::path dir;
  // One folder per test and process: ctest runs the tests of this fixture side by side, and a
  // shared folder let one test's files show up in another's "writes nothing" check.
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("polyskel_skeleton_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  void write_text(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
};

TEST_F(SkeletonIo, skel_round_trip_is_exact) {
  const SkeletonGraph g = sample_graph();
  write_skeleton(dir / "g.skel", g);
  const SkeletonGraph r = read_skeleton(dir / "g.skel");
  EXPECT_EQ(r.nodes, g.nodes);
  EXPECT_EQ(r.radius, g.radius);
  EXPECT_EQ(canonical(r).edges, g.edges);
  std::ifstream in(dir / "g.skel");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST");
}

TEST_F(SkeletonIo, cg_and_obj_round_trips_keep_geometry_and_edges) {
  const SkeletonGraph g = sample_graph();
  for (const char* name : {"g.cg", "g.obj", "G.OBJ"}) {
    write_skeleton(dir / name, g);
    const SkeletonGraph r = read_skeleton(dir / name);
    EXPECT_EQ(r.nodes, g.nodes) << name;
    EXPECT_EQ(canonical(r).edges, g.edges) << name;
    EXPECT_TRUE((r.radius.array() < 0).all()) << name;  // these formats carry no radius
  }
  std::ifstream in(dir / "g.cg");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "# D:3 NV:5 NE:5");
}

TEST_F(SkeletonIo, malformed_files_name_file_and_line) {
  write_text(dir / "a.skel", "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n2\n0 0 0 0 1 1 1\n1 1 0 0 1 1 7\n");
  try {
    read_skeleton(dir / "a.skel");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("a.skel"), std::string::npos);
  }
  write_text(dir / "b.skel", "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST\n3\n0 0 0 0 1 0\n");
  EXPECT_THROW(read_skeleton(dir / "b.skel"), IoError);  // truncated
  write_text(dir / "c.cg", "# D:3 NV:2 NE:1\nv 0 0 0\nv 1 0 0\ne 1 3\n");
  EXPECT_THROW(read_skeleton(dir / "c.cg"), IoError);  // index out of range
  write_text(dir / "d.obj", "v 0 0 nan\n");
  EXPECT_THROW(read_skeleton(dir / "d.obj"), IoError);
  write_text(dir / "e.cg", "# D:3 NV:3 NE:0\nv 0 0 0\n");
  EXPECT_THROW(read_skeleton(dir / "e.cg"), IoError);  // header count mismatch
  EXPECT_THROW(read_skeleton(dir / "missing.skel"), IoError);
  EXPECT_THROW(read_skeleton(dir / "x.txt"), InvalidInputError);
}

TEST_F(SkeletonIo, bad_graph_or_extension_writes_nothing) {
  SkeletonGraph g = sample_graph();
  g.edges.push_back({0, 9});
  EXPECT_THROW(write_skeleton(dir / "bad.skel", g), InvalidInputError);
  EXPECT_FALSE(fs::exists(dir / "bad.skel"));
  EXPECT_THROW(write_skeleton(dir / "bad.ply", sample_graph()), InvalidInputError);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(SkeletonGraph, stats_and_smoothing_keep_leaves_and_joints) {
  const SkeletonGraph g = sample_graph();
  const SkeletonStats s = compute_stats(g);
  EXPECT_EQ(s.nodes, 5);
  EXPECT_EQ(s.edges, 5);
  EXPECT_EQ(s.loops, 1);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.leaves, 2);  // nodes 0 and 4
  EXPECT_EQ(s.joints, 2);  // nodes 1 and 2
  const SkeletonGraph smooth = laplacian_smoothing(g, {5, 0.5});
  const auto deg = degrees(g);
  for (int i = 0; i < g.n_nodes(); ++i)
    if (deg[static_cast<std::size_t>(i)] != 2) {
      EXPECT_EQ(smooth.node(i), g.node(i));
    }
  EXPECT_NE(smooth.node(3), g.node(3));
}

}  // namespace
}  // namespace polyskel::skeleton
