// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file
/// glTF 2.0 binary export (`.glb`) of a picture scene (shading.h), readable by Blender, the
/// browser viewer (`polyskel view`) and any glTF viewer. Written with Debian's tinygltf.
///
/// Layout: one scene; one node per layer, named after the layer ("mesh", "labels",
/// "polycube", "hex mesh", "pose 1", "skeleton", ...). A mesh layer is one TRIANGLES primitive
/// with unshared vertices (flat shading: POSITION, NORMAL, and COLOR_0 as linear float RGB when
/// the layer has per-face colours; glTF colours are linear, ours sRGB, so they are converted),
/// material double-sided, alphaMode BLEND when translucent. Each node's extras hold
/// {"layer": name}, since some loaders rewrite node names. A skeleton layer has a LINES
/// primitive (its edges, indexed) and a POINTS primitive (its nodes) whose custom attribute
/// `_RADIUS` holds the maximal-ball radii; its extras add {"node_scale": s}: node i is drawn as
/// a sphere of s x _RADIUS[i], as in the pictures. Every accessor has its count, type and
/// bufferView within the buffer, POSITION its min / max (glTF 2.0 §3.6.2: required), views
/// are 4-byte aligned (tests/render/gltf_export_test.cpp checks all of it).

#include <cstdint>
#include <filesystem>
#include <vector>

#include "polyskel/render/shading.h"

namespace polyskel::render {

/// The .glb bytes of `scene`. @throws InvalidInputError for an empty scene or bad colour
/// arrays, InternalError if tinygltf fails to serialise.
std::vector<std::uint8_t> encode_glb(const Scene& scene);

/// Writes encode_glb(scene) atomically. @throws InvalidInputError, IoError
void write_glb(const std::filesystem::path& path, const Scene& scene);

}  // namespace polyskel::render
