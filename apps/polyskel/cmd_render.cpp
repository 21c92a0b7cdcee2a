// SPDX-License-Identifier: GPL-3.0-or-later
// polyskel render INPUT... -o OUT.png|OUT.glb [--view front|side|top|iso|auto] [--size N]
//                 [--labels L.txt] [--axis-colors] [--skeleton S.skel] [--grid] [--glb G.glb]
// Pictures of meshes, labellings, PolyCubes, hex meshes, skeletons and pose pairs (issue 7).

#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "command.h"
#include "picture_inputs.h"
#include "polyskel/core/error.h"
#include "polyskel/core/timer.h"
#include "polyskel/io/labels_io.h"
#include "polyskel/render/gltf_export.h"
#include "polyskel/skeleton/skeleton_io.h"

namespace polyskel::cli {

namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::string glb;
  std::string labels;
  std::string skeleton;
  std::string title;
  bool axis_colors = false;
  bool json = false;
  render::PictureOptions picture;
};

bool has_extension(const std::string& path, const char* ext) {
  std::string e = fs::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ext;
}

int run_render(const RenderArgs& a) {
  a.picture.validate();
  const bool out_png = has_extension(a.output, ".png"), out_glb = has_extension(a.output, ".glb");
  if (!out_png && !out_glb) throw InvalidInputError(fmt::format("-o {}: the output must end in .png or .glb", a.output));
  if (!a.glb.empty() && !has_extension(a.glb, ".glb")) throw InvalidInputError(fmt::format("--glb {}: must end in .glb", a.glb));
  Timer timer;
  render::PictureContent content;
  for (const auto& input : a.inputs) add_picture_input(content, input);
  content.title = a.title.empty() ? fs::path(a.inputs.front()).filename().string() : a.title;
  if (!a.labels.empty() || a.axis_colors) {
    if (content.surfaces.empty()) throw InvalidInputError("--labels and --axis-colors need a surface mesh INPUT");
    auto& s = content.surfaces.front();
    if (!a.labels.empty()) s.labels = io::read_labels(a.labels, s.mesh.n_faces());
    s.labels_from_normals = a.labels.empty();
  }
  if (!a.skeleton.empty()) content.skeleton = skeleton_layer(skeleton::read_skeleton(a.skeleton));
  const double read_seconds = timer.seconds();
  timer.reset();

  const fs::path out(a.output);
  if (out.has_parent_path()) ensure_output_folder(out.parent_path());
  if (out_png) {
    render::write_picture(out, content, a.picture);
  } else {
    render::write_glb(out, render::picture_scene(content, a.picture));
  }
  if (!a.glb.empty()) {
    if (fs::path(a.glb).has_parent_path()) ensure_output_folder(fs::path(a.glb).parent_path());
    render::write_glb(a.glb, render::picture_scene(content, a.picture));
  }
  const double render_seconds = timer.seconds();
  nlohmann::json report{{"inputs", a.inputs},
                        {"output", a.output},
                        {"view", a.picture.grid ? "grid" : a.picture.view},
                        {"size", a.picture.size},
                        {"read_seconds", read_seconds},
                        {"render_seconds", render_seconds}};
  if (!a.glb.empty()) report["glb"] = a.glb;
  std::string text = fmt::format("wrote {}{} ({:.2f} s)\n", a.output, a.glb.empty() ? "" : " and " + a.glb,
                                 read_seconds + render_seconds);
  print_report(a.json, report, text);
  return 0;
}

}  // namespace

void register_render(CLI::App& app, const GlobalOptions& /*global*/) {
  auto* command = app.add_subcommand(
      "render", "pictures (PNG) and glTF of meshes, labellings, PolyCubes, hex meshes, skeletons and pose pairs");
  auto a = std::make_shared<RenderArgs>();
  command->add_option("INPUT", a->inputs,
                      "meshes (.obj .off .ply .stl) or volumes (.mesh .vtk); two meshes: poses overlaid")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("-o,--output", a->output, "picture (.png) or glTF binary (.glb)")->required();
  command->add_option("--view", a->picture.view, "front, side, top, iso or auto (least-spread axis, tilted)")
      ->check(CLI::IsMember(render::view_names()))
      ->capture_default_str();
  command->add_option("--size", a->picture.size, "picture width and height in pixels")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  command->add_flag("--grid", a->picture.grid, "front, side, top and iso views in a 2 x 2 grid");
  command->add_option("--labels", a->labels, "colour the first mesh by this labelling (one label per triangle)")
      ->check(CLI::ExistingFile);
  command->add_flag("--axis-colors", a->axis_colors, "colour the first mesh's faces by their closest axis (a PolyCube)");
  command->add_option("--skeleton", a->skeleton, "draw this skeleton (.skel .cg .obj) over the translucent mesh")
      ->check(CLI::ExistingFile);
  command->add_option("--glb", a->glb, "also write the scene as glTF binary");
  command->add_option("--title", a->title, "caption (default: the first input's file name)");
  command->add_option("--supersampling", a->picture.supersampling, "samples per pixel side (anti-aliasing)")
      ->check(CLI::Range(1, 4))
      ->capture_default_str();
  command->add_flag("--json", a->json, "machine-readable report on stdout");
  set_command_body(command, [a] { return run_render(*a); });
}

}  // namespace polyskel::cli
