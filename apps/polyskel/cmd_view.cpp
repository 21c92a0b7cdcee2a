// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel view DIR [--port N] [--max-seconds S]: serves, on 127.0.0.1 only, the browser viewer
// (viewer/, three.js bundled at build time) showing the results found in DIR, and prints the
// address. The scene is built once at start from DIR's files (scene.glb); /api/results lists
// the layers and the report.json files.

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "command.h"
#include "picture_inputs.h"
#include "polyskel/core/error.h"
#include "polyskel/io/labels_io.h"
#include "polyskel/render/gltf_export.h"
#include "polyskel/skeleton/skeleton_io.h"

#ifndef POLYSKEL_VIEWER_DIR
#define POLYSKEL_VIEWER_DIR ""
#endif

namespace polyskel::cli {

namespace {

namespace fs = std::filesystem;

struct ViewArgs {
  std::string folder;
  int port = 0;
  double max_seconds = 0.0;
  std::string viewer_dir;
};

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// What the page shows: the scene (one glTF node per layer) and the reports.
struct FolderResults {
  render::Scene scene;
  std::vector<std::string> hidden;  // layers shown unchecked at start
  nlohmann::json layer_info = nlohmann::json::object();  // per layer: its numbers (sizes, quality)
  nlohmann::json reports = nlohmann::json::object();
  std::vector<std::string> skipped;  // files that could not be read
};

// The numbers the page lists under a layer, for results that come without a report.json.
nlohmann::json mesh_info(const render::MeshLayer& m) {
  return {{"triangles", m.mesh.n_faces()}, {"vertices", m.mesh.n_vertices()}};
}

nlohmann::json skeleton_info(const render::SkeletonLayer& s) {
  nlohmann::json info{{"nodes", s.nodes.rows()}, {"edges", s.edges.size()}};
  if (s.radius.size() > 0 && s.radius.maxCoeff() > 0.0)
    info.update({{"radius min", s.radius.minCoeff()}, {"radius mean", s.radius.mean()}, {"radius max", s.radius.maxCoeff()},
                 {"sphere radius / ball radius", s.node_scale}});
  return info;
}

nlohmann::json volume_info(const render::PictureContent::Volume& v) {
  if (v.cell_quality.size() == 0) return {{"boundary triangles", v.boundary.surface.n_faces()}};
  return {{"hexahedra", v.cell_quality.size()},
          {"scaled jacobian min", v.cell_quality.minCoeff()},
          {"scaled jacobian mean", v.cell_quality.mean()},
          {"inverted (sj <= 0)", (v.cell_quality.array() <= 0.0).count()}};
}

// Adds `from`'s layers, named "<layer>: <file>", with their numbers.
void append(FolderResults& into, render::Scene&& from, const std::string& file,
            const std::optional<render::PictureContent::Volume>& volume = std::nullopt) {
  for (auto& m : from.meshes) {
    m.name = fmt::format("{}: {}", m.name, file);
    into.layer_info[m.name] = volume && (m.name.rfind("hex mesh", 0) == 0 || m.name.rfind("tet mesh", 0) == 0)
                                  ? volume_info(*volume)
                                  : mesh_info(m);
    into.scene.meshes.push_back(std::move(m));
  }
  for (auto& s : from.skeletons) {
    s.name = fmt::format("{}: {}", s.name, file);
    into.layer_info[s.name] = skeleton_info(s);
    into.scene.skeletons.push_back(std::move(s));
  }
}

// A skeleton written as .obj (polyskel skeleton -o S.obj: 'v' and 'l' lines, no faces).
bool is_skeleton_obj(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  bool lines = false;
  while (std::getline(in, line)) {
    if (line.rfind("f ", 0) == 0) return false;
    if (line.rfind("l ", 0) == 0 || line.rfind("e ", 0) == 0) lines = true;
  }
  return lines;
}

// Recognised files, up to two folder levels: labeling.txt (with surface.obj or labeling.ply
// beside it), polycube.obj (axis colours), volumes (.mesh, .vtk), skeletons (.skel, .cg),
// other surface meshes, report.json.
FolderResults scan_folder(const fs::path& root) {
  FolderResults out;
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it.depth() > 1) it.disable_recursion_pending();
    if (it->is_regular_file()) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  std::set<fs::path> used;
  const auto rel = [&](const fs::path& p) { return fs::relative(p, root).generic_string(); };
  const auto attempt = [&](const fs::path& p, const std::function<void()>& body) {
    try {
      body();
      used.insert(p);
    } catch (const Error& e) {
      out.skipped.push_back(fmt::format("{}: {}", rel(p), e.what()));
    }
  };
  for (const auto& p : files) {
    if (p.filename() == "report.json") {
      try {
        std::ifstream in(p);
        out.reports[rel(p)] = nlohmann::json::parse(in);
      } catch (const std::exception& e) {
        out.skipped.push_back(fmt::format("{}: {}", rel(p), e.what()));
      }
      used.insert(p);
    }
  }
  for (const auto& p : files) {
    if (p.filename() != "labeling.txt") continue;
    const fs::path dir = p.parent_path();
    const fs::path surface = fs::exists(dir / "surface.obj") ? dir / "surface.obj" : dir / "labeling.ply";
    if (!fs::exists(surface)) continue;
    attempt(p, [&] {
      render::PictureContent c;
      TriMesh mesh = read_input_mesh(surface);
      Eigen::VectorXi labels = io::read_labels(p, mesh.n_faces());
      c.surfaces.push_back({rel(surface), std::move(mesh), std::move(labels), false});
      append(out, render::picture_scene(c), rel(p));
      used.insert(surface);
    });
  }
  for (const auto& p : files) {
    if (used.count(p)) continue;
    const std::string ext = lower_extension(p);
    fs::path same_stem_mesh = p;
    same_stem_mesh.replace_extension(".mesh");
    if (p.filename() == "polycube.obj") {
      attempt(p, [&] {
        render::PictureContent c;
        c.surfaces.push_back({rel(p), read_input_mesh(p), std::nullopt, true});
        append(out, render::picture_scene(c), rel(p));
      });
    } else if (ext == ".vtk" && fs::exists(same_stem_mesh)) {
      // polycube writes its hex mesh as hex.mesh and hex.vtk: one layer is enough.
      continue;
    } else if (ext == ".mesh" || ext == ".vtk") {
      attempt(p, [&] {
        render::PictureContent c;
        add_picture_input(c, p);
        render::Scene s = render::picture_scene(c);
        for (const auto& m : s.meshes)
          if (m.name == "tet mesh") out.hidden.push_back(fmt::format("{}: {}", m.name, rel(p)));
        append(out, std::move(s), rel(p), c.volume);
      });
    } else if (ext == ".skel" || ext == ".cg" || (ext == ".obj" && is_skeleton_obj(p))) {
      attempt(p, [&] {
        render::Scene s;
        s.skeletons.push_back(skeleton_layer(skeleton::read_skeleton(p)));
        append(out, std::move(s), rel(p));
      });
    } else if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl") {
      attempt(p, [&] {
        render::PictureContent c;
        c.surfaces.push_back({rel(p), read_input_mesh(p), std::nullopt, false});
        append(out, render::picture_scene(c), rel(p));
      });
    }
  }
  // A skeleton is seen through the surfaces: make them translucent when there is one.
  if (!out.scene.skeletons.empty())
    for (auto& m : out.scene.meshes) m.opacity = std::min(m.opacity, 0.45);
  // Results of one folder overlap in space (a labelling, its PolyCube and its hex mesh): show
  // the first surface layer and the skeletons at start, list the others unchecked.
  for (std::size_t k = 1; k < out.scene.meshes.size(); ++k)
    if (std::find(out.hidden.begin(), out.hidden.end(), out.scene.meshes[k].name) == out.hidden.end())
      out.hidden.push_back(out.scene.meshes[k].name);
  return out;
}

fs::path find_viewer(const std::string& given) {
  std::vector<fs::path> candidates;
  if (!given.empty()) candidates.emplace_back(given);
  candidates.emplace_back(POLYSKEL_VIEWER_DIR);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "polyskel" / "viewer");
  for (const auto& c : candidates)
    if (!c.empty() && fs::exists(c / "index.html") && fs::exists(c / "vendor" / "three" / "build" / "three.module.js"))
      return c;
  throw IoError(given.empty() ? std::string(POLYSKEL_VIEWER_DIR) : given,
                "viewer page not found (it is built with npm by scripts/build_viewer.sh; is npm installed?)");
}

std::string content_type(const fs::path& p) {
  const std::string e = lower_extension(p);
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".glb") return "model/gltf-binary";
  return "application/octet-stream";
}

void send_all(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;
    sent += static_cast<std::size_t>(n);
  }
}

void respond(int fd, int code, const std::string& type, const std::string& body) {
  const char* reason = code == 200 ? "OK" : code == 404 ? "Not Found" : code == 405 ? "Method Not Allowed" : "Bad Request";
  send_all(fd, fmt::format("HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n"
                           "Connection: close\r\n\r\n",
                           code, reason, type, body.size()) +
                   body);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What the server hands out.
struct Site {
  fs::path viewer;       ///< the built page
  std::string api_body;  ///< /api/results
  std::string glb;       ///< /scene.glb ("" when there is no layer)
};

/// Reads one request from `client`, answers it and closes the connection.
void answer(const Site& site, int client) {
  timeval timeout{5, 0};
  ::setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  std::string request;
  char buffer[4096];
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
    const ssize_t n = ::recv(client, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    request.append(buffer, static_cast<std::size_t>(n));
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target;
  line >> method >> target;
  target = target.substr(0, target.find_first_of("?#"));
  if (request.empty()) {
    // A spare connection that never sent anything: nothing to answer.
  } else if (method != "GET" && method != "HEAD") {
    respond(client, 405, "text/plain", "only GET\n");
  } else if (target == "/" || target == "/index.html") {
    respond(client, 200, content_type("index.html"), read_file(site.viewer / "index.html"));
  } else if (target == "/api/results") {
    respond(client, 200, "application/json", site.api_body);
  } else if (target == "/scene.glb" && !site.glb.empty()) {
    respond(client, 200, content_type("scene.glb"), site.glb);
  } else if (target.size() > 1 && target[1] != '/' && target.find("..") == std::string::npos &&
             target.find('\\') == std::string::npos && fs::is_regular_file(site.viewer / target.substr(1))) {
    respond(client, 200, content_type(target), read_file(site.viewer / target.substr(1)));
  } else {
    respond(client, 404, "text/plain", "not found\n");
  }
  // Half-close, then drain what the browser still sends: closing a socket with unread input
  // makes the kernel answer with a reset, which can discard the end of the response in flight.
  ::shutdown(client, SHUT_WR);
  timeval drain{1, 0};
  ::setsockopt(client, SOL_SOCKET, SO_RCVTIMEO, &drain, sizeof drain);
  while (::recv(client, buffer, sizeof buffer, 0) > 0) {
  }
  ::close(client);
}

void serve(const ViewArgs& a) {
  if (!fs::exists(a.folder)) throw IoError(a.folder, "no such folder");
  if (!fs::is_directory(a.folder)) throw IoError(a.folder, "not a folder (polyskel view takes a folder of results)");
  const fs::path folder = fs::canonical(a.folder);
  FolderResults results = scan_folder(folder);
  if (results.scene.meshes.empty() && results.scene.skeletons.empty() && results.reports.empty())
    throw InvalidInputError(fmt::format(
        "nothing to show in {}: no mesh, labelling, PolyCube, volume mesh, skeleton or report.json{}", a.folder,
        results.skipped.empty() ? std::string() : fmt::format(" ({} file(s) unreadable: {})", results.skipped.size(), results.skipped.front())));
  const fs::path viewer = find_viewer(a.viewer_dir);
  std::string glb;
  if (!results.scene.meshes.empty() || !results.scene.skeletons.empty()) {
    const auto bytes = render::encode_glb(results.scene);
    glb.assign(bytes.begin(), bytes.end());
  }
  nlohmann::json api{{"folder", folder.string()}, {"layers", nlohmann::json::array()}, {"hidden", results.hidden},
                     {"reports", results.reports}, {"layer_info", results.layer_info}, {"skipped", results.skipped}};
  for (const auto& m : results.scene.meshes) api["layers"].push_back(m.name);
  for (const auto& s : results.scene.skeletons) api["layers"].push_back(s.name);
  const std::string api_body = api.dump();

  const int server = ::socket(AF_INET, SOCK_STREAM, 0);
  if (server < 0) throw IoError("127.0.0.1", "cannot open a socket");
  const int yes = 1;
  ::setsockopt(server, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // 127.0.0.1 only, never other interfaces
  addr.sin_port = htons(static_cast<std::uint16_t>(a.port));
  if (::bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(server, 16) != 0) {
    ::close(server);
    throw IoError(fmt::format("127.0.0.1:{}", a.port), "cannot listen (port in use?)");
  }
  socklen_t len = sizeof addr;
  ::getsockname(server, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  std::printf("polyskel view: %zu layers, %zu reports from %s\n", api["layers"].size(), results.reports.size(),
              folder.string().c_str());
  for (const auto& s : results.skipped) std::printf("  skipped %s\n", s.c_str());
  std::printf("serving on http://127.0.0.1:%d/ (Ctrl-C to stop)\n", port);
  std::fflush(stdout);

  // One thread per connection: browsers open spare connections that may stay silent, and a
  // single-threaded server would make the other requests wait behind them (seen as aborted
  // scene.glb requests). The site's data is shared, read-only, and outlives every thread.
  const auto site = std::make_shared<const Site>(Site{viewer, api_body, std::move(glb)});
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    if (a.max_seconds > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > a.max_seconds)
      break;
    pollfd p{server, POLLIN, 0};
    if (::poll(&p, 1, 200) <= 0) continue;
    const int client = ::accept(server, nullptr, nullptr);
    if (client < 0) continue;
    std::thread([site, client] { answer(*site, client); }).detach();
  }
  ::close(server);
}

}  // namespace

void register_view(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand(
      "view", "serve a browser viewer of the results in a folder (127.0.0.1 only; prints the address)");
  auto a = std::make_shared<ViewArgs>();
  // DIR is checked in the body (one error line, as every other failure), not by CLI11.
  command->add_option("DIR", a->folder, "folder with results (labeling.txt, polycube.obj, .mesh, .skel, report.json, ...)")
      ->required();
  command->add_option("--port", a->port, "port on 127.0.0.1 (0: any free port)")->check(CLI::Range(0, 65535))
      ->capture_default_str();
  command->add_option("--max-seconds", a->max_seconds, "stop after this many seconds (0: run until stopped)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--viewer-dir", a->viewer_dir, "use this built viewer page instead of the installed one");
  set_command_body(command, [a] {
    serve(*a);
    return 0;
  });
}

}  // namespace polyskel::cli
