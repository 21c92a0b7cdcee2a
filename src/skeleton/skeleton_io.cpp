// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/skeleton_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "polyskel/core/atomic_file.h"
#include "polyskel/core/error.h"

namespace polyskel::skeleton {

namespace fs = std::filesystem;

SkeletonFormat skeleton_format_from_path(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".skel") return SkeletonFormat::Skel;
  if (ext == ".cg") return SkeletonFormat::Cg;
  if (ext == ".obj") return SkeletonFormat::Obj;
  throw InvalidInputError(fmt::format(
      "skeleton file '{}': unknown extension '{}' (use .skel, .cg or .obj)", path.string(), ext));
}

namespace {

constexpr const char* kSkelHeader = "ID Cx Cy Cz RADIUS #NEIGHBORS NEIGHBORS_LIST";

std::string num(double v) { return fmt::format("{:.17g}", v); }

void write_skel(std::ostream& out, const SkeletonGraph& g) {
  const auto adj = adjacency(g);
  out << kSkelHeader << '\n' << g.n_nodes() << '\n';
  for (int i = 0; i < g.n_nodes(); ++i) {
    out << i << ' ' << num(g.nodes(i, 0)) << ' ' << num(g.nodes(i, 1)) << ' ' << num(g.nodes(i, 2))
        << ' ' << num(g.radius(i)) << ' ' << adj[static_cast<std::size_t>(i)].size();
    for (const int j : adj[static_cast<std::size_t>(i)]) out << ' ' << j;
    out << '\n';
  }
}

void write_cg(std::ostream& out, const SkeletonGraph& g) {
  out << "# D:3 NV:" << g.n_nodes() << " NE:" << g.n_edges() << '\n';
  for (int i = 0; i < g.n_nodes(); ++i)
    out << "v " << num(g.nodes(i, 0)) << ' ' << num(g.nodes(i, 1)) << ' ' << num(g.nodes(i, 2)) << '\n';
  for (const auto& [a, b] : g.edges) out << "e " << a + 1 << ' ' << b + 1 << '\n';
}

void write_obj(std::ostream& out, const SkeletonGraph& g) {
  out << "# polyskel curve-skeleton: " << g.n_nodes() << " nodes, " << g.n_edges() << " edges\n";
  for (int i = 0; i < g.n_nodes(); ++i)
    out << "v " << num(g.nodes(i, 0)) << ' ' << num(g.nodes(i, 1)) << ' ' << num(g.nodes(i, 2)) << '\n';
  for (const auto& [a, b] : g.edges) out << "l " << a + 1 << ' ' << b + 1 << '\n';
}

/// Line-by-line reader that names the file and line in every error.
class LineReader {
 public:
  explicit LineReader(const fs::path& path) : path_(path), in_(path) {
    if (!in_) throw IoError(path.string(), "cannot open file");
  }
  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") != std::string::npos) return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const { throw IoError(path_.string(), what, line_no_); }
  [[nodiscard]] long line() const { return line_no_; }

 private:
  fs::path path_;
  std::ifstream in_;
  long line_no_ = 0;
};

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  for (std::string t; s >> t;) out.push_back(t);
  return out;
}

double to_double(const LineReader& r, const std::string& t) {
  double v = 0.0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec != std::errc() || res.ptr != t.data() + t.size() || !std::isfinite(v))
    r.fail(fmt::format("'{}' is not a finite number", t));
  return v;
}

long to_long(const LineReader& r, const std::string& t) {
  long v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec != std::errc() || res.ptr != t.data() + t.size()) r.fail(fmt::format("'{}' is not an integer", t));
  return v;
}

SkeletonGraph from_lists(const std::vector<Eigen::Vector3d>& V, const std::vector<double>& R,
                         std::vector<std::array<int, 2>> E) {
  SkeletonGraph g;
  g.nodes.resize(static_cast<Eigen::Index>(V.size()), 3);
  g.radius.resize(static_cast<Eigen::Index>(V.size()));
  for (std::size_t i = 0; i < V.size(); ++i) {
    g.nodes.row(static_cast<Eigen::Index>(i)) = V[i].transpose();
    g.radius(static_cast<Eigen::Index>(i)) = R[i];
  }
  g.edges = std::move(E);
  return g;
}

SkeletonGraph read_skel(const fs::path& path) {
  LineReader r(path);
  std::string line;
  if (!r.next(line)) r.fail("empty file");
  auto head = tokens(line);
  if (head.empty() || head[0] != "ID") r.fail(fmt::format("expected the header '{}'", kSkelHeader));
  if (!r.next(line)) r.fail("missing node count");
  auto t = tokens(line);
  const long n = t.size() == 1 ? to_long(r, t[0]) : -1;
  if (n < 0) r.fail("expected the node count on its own line");
  std::vector<Eigen::Vector3d> V;
  std::vector<double> R;
  std::vector<long> ids;
  std::vector<std::vector<long>> nbrs;
  for (long i = 0; i < n; ++i) {
    if (!r.next(line)) r.fail(fmt::format("file ends after {} of {} nodes", i, n));
    t = tokens(line);
    if (t.size() < 6) r.fail("a node line needs 'id x y z radius k n1 .. nk'");
    const long k = to_long(r, t[5]);
    if (k < 0 || static_cast<long>(t.size()) != 6 + k)
      r.fail(fmt::format("node line announces {} neighbours but has {}", k, static_cast<long>(t.size()) - 6));
    ids.push_back(to_long(r, t[0]));
    V.emplace_back(to_double(r, t[1]), to_double(r, t[2]), to_double(r, t[3]));
    R.push_back(to_double(r, t[4]));
    std::vector<long> nb;
    for (long j = 0; j < k; ++j) nb.push_back(to_long(r, t[static_cast<std::size_t>(6 + j)]));
    nbrs.push_back(std::move(nb));
  }
  if (r.next(line)) r.fail("unexpected content after the last node");
  std::map<long, int> index;
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (!index.emplace(ids[i], static_cast<int>(i)).second)
      throw IoError(path.string(), fmt::format("duplicate node id {}", ids[i]));
  std::vector<std::array<int, 2>> E;
  for (std::size_t i = 0; i < nbrs.size(); ++i)
    for (const long m : nbrs[i]) {
      const auto it = index.find(m);
      if (it == index.end())
        throw IoError(path.string(), fmt::format("node {} lists unknown neighbour {}", ids[i], m));
      const int a = static_cast<int>(i), b = it->second;
      if (a == b) throw IoError(path.string(), fmt::format("node {} lists itself as a neighbour", ids[i]));
      if (a < b) E.push_back({a, b});
      else E.push_back({b, a});
    }
  return canonical(from_lists(V, R, E));
}

// .cg and .obj: 'v' lines then 1-based 'e' / 'l' lines.
SkeletonGraph read_vertex_edge(const fs::path& path, bool cg) {
  LineReader r(path);
  std::string line;
  std::vector<Eigen::Vector3d> V;
  std::vector<std::array<long, 2>> raw;
  long announced_v = -1, announced_e = -1;
  while (r.next(line)) {
    const auto t = tokens(line);
    if (t[0][0] == '#') {
      if (cg && line.find("NV:") != std::string::npos) {
        for (const auto& s : t) {
          if (s.rfind("NV:", 0) == 0) announced_v = to_long(r, s.substr(3));
          if (s.rfind("NE:", 0) == 0) announced_e = to_long(r, s.substr(3));
        }
      }
      continue;
    }
    if (t[0] == "v") {
      if (t.size() < 4) r.fail("a 'v' line needs three coordinates");
      V.emplace_back(to_double(r, t[1]), to_double(r, t[2]), to_double(r, t[3]));
    } else if ((cg && t[0] == "e") || (!cg && t[0] == "l")) {
      if (t.size() < 3 || (cg && t.size() != 3)) r.fail(fmt::format("bad '{}' line", t[0]));
      std::vector<long> idx;
      for (std::size_t k = 1; k < t.size(); ++k) {
        const std::string s = t[k].substr(0, t[k].find('/'));
        long i = to_long(r, s);
        if (i < 0) i = static_cast<long>(V.size()) + i + 1;  // OBJ relative index
        if (i < 1) r.fail(fmt::format("index {} out of range (indices are 1-based)", t[k]));
        idx.push_back(i - 1);
      }
      for (std::size_t k = 0; k + 1 < idx.size(); ++k) raw.push_back({idx[k], idx[k + 1]});
    } else if (cg) {
      r.fail(fmt::format("unexpected '{}' line", t[0]));
    }  // OBJ: other statements (g, o, s, ...) are ignored
  }
  if (cg && announced_v >= 0 && announced_v != static_cast<long>(V.size()))
    throw IoError(path.string(), fmt::format("header announces {} vertices, file has {}", announced_v, V.size()));
  if (cg && announced_e >= 0 && announced_e != static_cast<long>(raw.size()))
    throw IoError(path.string(), fmt::format("header announces {} edges, file has {}", announced_e, raw.size()));
  std::vector<std::array<int, 2>> E;
  for (const auto& [a, b] : raw) {
    if (a >= static_cast<long>(V.size()) || b >= static_cast<long>(V.size()))
      throw IoError(path.string(), fmt::format("edge ({}, {}) refers to a missing vertex ({} vertices)", a + 1,
                                               b + 1, V.size()));
    if (a == b) throw IoError(path.string(), fmt::format("edge ({}, {}) is a self-loop", a + 1, b + 1));
    E.push_back({static_cast<int>(a), static_cast<int>(b)});
  }
  return from_lists(V, std::vector<double>(V.size(), -1.0), std::move(E));
}

}  // namespace

void write_skeleton(const fs::path& path, const SkeletonGraph& graph) {
  validate(graph);
  const SkeletonFormat format = skeleton_format_from_path(path);
  write_file_atomically(path, [&](std::ostream& out) {
    switch (format) {
      case SkeletonFormat::Skel: write_skel(out, graph); break;
      case SkeletonFormat::Cg: write_cg(out, graph); break;
      case SkeletonFormat::Obj: write_obj(out, graph); break;
    }
  });
}

SkeletonGraph read_skeleton(const fs::path& path) {
  const SkeletonFormat format = skeleton_format_from_path(path);
  if (!fs::is_regular_file(path)) throw IoError(path.string(), "no such file");
  switch (format) {
    case SkeletonFormat::Skel: return read_skel(path);
    case SkeletonFormat::Cg: return read_vertex_edge(path, true);
    case SkeletonFormat::Obj: return read_vertex_edge(path, false);
  }
  throw InternalError("unreachable skeleton format");
}

}  // namespace polyskel::skeleton
