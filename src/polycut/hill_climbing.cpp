// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/polycut/hill_climbing.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <limits>
#include <optional>

#include "polyskel/core/log.h"
#include "polyskel/core/timer.h"
#include "polyskel/geometry/mesh_measures.h"
#include "polyskel/polycut/labeling_constraints.h"
#include "polyskel/polycut/labeling_defects.h"
#include "polyskel/polycut/validity_repair.h"

namespace polyskel::polycut {

namespace {

/// Branch b biases the labels of axis kBranchAxis[b] by kBranchSign[b] * delta:
/// +1 is "less" (the axis becomes costlier), -1 is "more".
constexpr std::array<int, 6> kBranchAxis = {0, 0, 1, 1, 2, 2};
constexpr std::array<double, 6> kBranchSign = {+1.0, -1.0, +1.0, -1.0, +1.0, -1.0};
constexpr int kNumBranches = 6;
/// Vertex rings around a newly frozen chart copied with it into the other branches.
constexpr int kSurroundingRings = 3;

struct Branch {
  Labeling labels;
  Eigen::Matrix<double, Eigen::Dynamic, 6> bias;
  ChartAnalysis analysis;
  LabelingDefects defects;  ///< turning points, zero-length PolyCube edges, unembeddable faces
  int n_charts = 0;
  bool valid = false;
  [[nodiscard]] int n_defects() const { return defects.total(); }
  [[nodiscard]] bool solved() const { return valid && n_defects() == 0; }
};

class HillClimber {
 public:
  HillClimber(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency, const PolycubeEnergy& problem,
              const HillClimbingOptions& options)
      : mesh_(mesh),
        adjacency_(adjacency),
        problem_(problem),
        options_(options),
        radius_(options.bias_radius_rel * geometry::bounding_box(mesh.V).diagonal()),
        bias_scale_(std::max(1.0, problem.compactness() / 3.0)),
        max_bias_(options.max_bias * bias_scale_),
        locator_(mesh, radius_),
        face_areas_(geometry::face_areas(mesh)),
        face_normals_(geometry::face_normals(mesh)),
        mean_edge_length_(geometry::mean_edge_length(mesh)),
        allowed_(static_cast<size_t>(mesh.n_faces()), kAllLabels),
        frozen_(static_cast<size_t>(mesh.n_faces()), 0) {
    straightening_ = options.straightening;
    straightening_.remove_zero_length_edges = options.zero_length_edges_are_defects;
    // The light straightening after each step (straighten_in_steps): two-chart moves only.
    step_straightening_ = straightening_;
    step_straightening_.corner_moves = false;
    step_straightening_.radii_in_edges = {3.0, 6.0};
    step_straightening_.compactness_factors = {3.0};
    step_straightening_.max_passes = 1;
  }

  HillClimbingResult run(const Labeling& initial, const ProgressCallback& progress) {
    HillClimbingResult result;
    Timer timer;
    // Beyond the thesis: wiggles are straightened before any biasing; what is left needs
    // the search (and a labelling with few turning points is often solved right here).
    Branch start;
    start.labels = initial;
    start.bias = Eigen::Matrix<double, Eigen::Dynamic, 6>::Zero(mesh_.n_faces(), 6);
    evaluate(start);
    straighten(start, allowed_, result);
    result.n_flipped_charts += flip_backward_charts(start);
    std::vector<Branch> branches(kNumBranches, start);
    bool restart = options_.strategy == HillClimbingStrategy::Restart;
    result.used_restart = restart;
    int best_defects = std::numeric_limits<int>::max();
    int last_progress = 0;
    const int initial_defects = branches[0].n_defects();
    int solved = find_solved(branches);
    while (solved < 0) {
      if (result.iterations >= options_.max_iterations) {
        result.stop_reason = "iteration cap reached";
        break;
      }
      if (timer.seconds() > options_.max_seconds) {
        result.stop_reason = "time cap reached";
        break;
      }
      ++result.iterations;
      tbb::parallel_for(0, kNumBranches, [&](int b) {
        step(branches[static_cast<size_t>(b)], b);
      });
      const int newly_frozen = restart ? restart_on_event(branches, result) : freeze_good_charts(branches);
      result.n_frozen_charts += newly_frozen;
      int min_defects = std::numeric_limits<int>::max();
      for (const auto& branch : branches) min_defects = std::min(min_defects, branch.n_defects());
      if (newly_frozen > 0 || min_defects < best_defects) {
        last_progress = result.iterations;
        best_defects = std::min(best_defects, min_defects);
      }
      remember_if_best(branches);
      if (options_.strategy == HillClimbingStrategy::Auto &&
          result.iterations - last_progress >= options_.stall_iterations) {
        // Stalled: thaw the frozen charts around the turning points left, restart every
        // branch from the best one, and keep restarting on events from now on.
        restart = true;
        result.used_restart = true;
        Branch best = branches[static_cast<size_t>(best_branch(branches))];
        if (straighten(best, allowed_, result)) {
          branches[0] = std::move(best);
          solved = 0;
          break;
        }
        // Every third stall releases every frozen chart: a search pinned by its own frozen
        // charts is often solved in a few dozen iterations from a fresh start (bimba: 1
        // turning point left after 600 iterations, solved in 42 restarted from there).
        result.n_flipped_charts += flip_backward_charts(best);
        ++n_stalls_;
        result.n_thawed_charts += n_stalls_ % options_.full_thaw_every_stalls == 0 ? thaw_all() : thaw_near_defects(best);
        result.n_dissolved_charts += dissolve_charts_at_defects(best);
        for (auto& branch : branches) {
          branch = best;
          branch.bias.setZero();
        }
        last_progress = result.iterations;
        best_defects = std::numeric_limits<int>::max();
      }
      solved = find_solved(branches);
      logger().debug("hill climbing {}: {:.2f}s, frozen {}, defects per branch {} {} {} {} {} {}",
                     result.iterations, timer.seconds(), result.n_frozen_charts, branches[0].n_defects(),
                     branches[1].n_defects(), branches[2].n_defects(), branches[3].n_defects(),
                     branches[4].n_defects(), branches[5].n_defects());
      if (initial_defects > 0)
        report_progress(progress, "hill climbing",
                        std::max(static_cast<double>(result.iterations) / options_.max_iterations,
                                 1.0 - static_cast<double>(min_defects) / initial_defects));
    }
    if (solved < 0) {
      // Out of time or iterations: the best labelling seen (the search may have wandered off
      // it), straightened with the frozen charts released.
      const int best = best_branch(branches);
      if (best_seen_ && better(*best_seen_, branches[static_cast<size_t>(best)]))
        branches[static_cast<size_t>(best)] = *best_seen_;
      if (straighten(branches[static_cast<size_t>(best)], {}, result)) solved = best;
    }
    const int chosen = solved >= 0 ? solved : best_branch(branches);
    result.labels = branches[static_cast<size_t>(chosen)].labels;
    result.converged = solved >= 0;
    if (result.converged) result.stop_reason = "valid and monotone";
    return result;
  }

 private:
  void evaluate(Branch& branch) const {
    branch.analysis = analyze_charts(mesh_, adjacency_, branch.labels);
    branch.defects = find_labeling_defects(mesh_, branch.analysis, options_.turning_points,
                                           {.zero_length_edges = options_.zero_length_edges_are_defects,
                                            .unrealisable_faces = options_.unrealisable_faces_are_defects});
    branch.n_charts = branch.analysis.n_charts();
    branch.valid = branch.analysis.valid();
  }

  /// Valid first, then fewer defects.
  static bool better(const Branch& x, const Branch& y) {
    return std::pair(!x.valid, x.n_defects()) < std::pair(!y.valid, y.n_defects());
  }

  /// Keeps a copy of the best labelling of the search so far.
  void remember_if_best(const std::vector<Branch>& branches) {
    const Branch& best = branches[static_cast<size_t>(best_branch(branches))];
    if (!best_seen_ || better(best, *best_seen_)) best_seen_ = best;
  }

  /// Straightens the boundaries of a valid branch that still has defects (faces barred by
  /// `allowed` stay). Returns true when the branch is solved.
  bool straighten(Branch& branch, const std::vector<std::uint8_t>& allowed, HillClimbingResult& result) const {
    if (!options_.straighten_boundaries || !branch.valid || branch.n_defects() == 0) return branch.solved();
    const auto stats = straighten_turning_points(mesh_, adjacency_, problem_, branch.labels, allowed,
                                                 options_.turning_points, straightening_);
    result.n_straightened += stats.defects_before - stats.defects_after;
    logger().debug("straightening: {} -> {} defects ({} of {} moves kept)", stats.defects_before,
                   stats.defects_after, stats.moves_kept, stats.moves_tried);
    evaluate(branch);
    return branch.solved();
  }

  /// Biases the fidelity around every active turning point (and zero-length edge, and corner
  /// of an unembeddable face) and re-cuts there.
  void step(Branch& branch, int b) const {
    const int axis = kBranchAxis[static_cast<size_t>(b)];
    const double delta = kBranchSign[static_cast<size_t>(b)] * options_.bias_delta * bias_scale_;
    std::vector<int> near, region;
    std::vector<char> in_region(static_cast<size_t>(mesh_.n_faces()), 0);
    for (int v : defect_sites(branch)) {
      near.clear();
      locator_.faces_near(mesh_.vertex(v), radius_, near);
      for (int f : near)
        for (int l : {2 * axis, 2 * axis + 1})
          branch.bias(f, l) = std::clamp(branch.bias(f, l) + delta, -max_bias_, max_bias_);
      near.clear();
      locator_.faces_near(mesh_.vertex(v), 2.0 * radius_, near);
      for (int f : near)
        if (!frozen_[static_cast<size_t>(f)] && !in_region[static_cast<size_t>(f)]) {
          in_region[static_cast<size_t>(f)] = 1;
          region.push_back(f);
        }
    }
    std::sort(region.begin(), region.end());
    relabel_region(problem_, branch.labels, region, &branch.bias, &allowed_);
    evaluate(branch);
    if (!branch.valid) {
      repair_validity(mesh_, adjacency_, problem_, branch.labels, allowed_);
      evaluate(branch);
    }
    if (options_.straighten_in_steps && branch.valid && branch.n_defects() > 0) {
      straighten_turning_points(mesh_, adjacency_, problem_, branch.labels, allowed_, options_.turning_points,
                                step_straightening_);
      evaluate(branch);
    }
  }

  /// Every vertex the search works around: the boundaries' sites, then those of the
  /// unembeddable faces and corners.
  static std::vector<int> defect_sites(const Branch& branch) {
    std::vector<int> sites;
    for (const auto& boundary : branch.defects.boundaries) sites.insert(sites.end(), boundary.sites.begin(), boundary.sites.end());
    sites.insert(sites.end(), branch.defects.unrealisable_sites.begin(), branch.defects.unrealisable_sites.end());
    return sites;
  }

  /// Does chart c touch a corner of an unembeddable face or corner? (Then it is never good:
  /// the PolyCube cannot be built around it as it is.)
  static bool at_unrealisable_site(const Branch& branch, int c) {
    for (int v : branch.defects.unrealisable_sites)
      for (int d : branch.analysis.vertex_charts.row(v))
        if (d == c) return true;
    return false;
  }

  /// Is chart c valid with all-monotone boundaries (the freezing criterion)?
  bool chart_is_good(const Branch& branch, int c) const {
    const auto& a = branch.analysis;
    const int label = a.chart_label[static_cast<size_t>(c)];
    if (a.chart_neighbours[static_cast<size_t>(c)].size() < 4) return false;
    if (at_unrealisable_site(branch, c)) return false;
    if (is_sliver(a, c)) return false;
    for (int b : a.chart_boundaries[static_cast<size_t>(c)]) {
      const auto& boundary = a.boundaries[static_cast<size_t>(b)];
      if (boundary.loop || boundary.axis < 0) return false;
      if (branch.defects.boundaries[static_cast<size_t>(b)].count > 0) return false;
      for (int end : {boundary.vertices.front(), boundary.vertices.back()})
        if (a.vertex_charts.row_size(end) >= 3 && a.boundary_valence[static_cast<size_t>(end)] != 3)
          return false;
    }
    for (int f : a.chart_faces[static_cast<size_t>(c)])
      for (int k = 0; k < 3; ++k)
        for (int d : a.vertex_charts.row(mesh_.F(f, k)))
          if (are_opposite(label, a.chart_label[static_cast<size_t>(d)])) return false;
    return true;
  }

  /// Beyond the thesis: is chart c a sliver, narrower (twice its area over its perimeter:
  /// the radius of a disc, the width of a strip) than options_.min_frozen_width_edges mean
  /// edge lengths? Biasing makes such strips along boundaries; their boundaries are too
  /// short for any turning point to show, so they look good, and frozen they pin the
  /// search (measured on the armadillo: 248 frozen charts, mostly strips, never valid).
  bool is_sliver(const ChartAnalysis& a, int c) const {
    double area = 0.0, perimeter = 0.0;
    for (int f : a.chart_faces[static_cast<size_t>(c)]) area += face_areas_(f);
    for (int b : a.chart_boundaries[static_cast<size_t>(c)]) {
      const auto& chain = a.boundaries[static_cast<size_t>(b)].vertices;
      for (size_t i = 0; i + 1 < chain.size(); ++i)
        perimeter += (mesh_.vertex(chain[i + 1]) - mesh_.vertex(chain[i])).norm();
    }
    return perimeter > 0.0 && 2.0 * area / perimeter < options_.min_frozen_width_edges * mean_edge_length_;
  }

  /// Freezes chart c of `branch` unless it conflicts with what is frozen already.
  bool freeze(const Branch& branch, int c) {
    const auto& faces = branch.analysis.chart_faces[static_cast<size_t>(c)];
    const int label = branch.analysis.chart_label[static_cast<size_t>(c)];
    for (int f : faces)
      if (frozen_[static_cast<size_t>(f)] || !(allowed_[static_cast<size_t>(f)] >> label & 1)) return false;
    frozen_charts_.push_back({faces, label});
    apply_frozen_chart(frozen_charts_.back());
    return true;
  }

  struct FrozenChart {
    std::vector<int> faces;
    int label;
  };

  /// Fixes a chart's faces and bars its ring from its label and the opposite one.
  void apply_frozen_chart(const FrozenChart& chart) {
    for (int f : chart.faces) {
      frozen_[static_cast<size_t>(f)] = 1;
      allowed_[static_cast<size_t>(f)] = static_cast<std::uint8_t>(1u << chart.label);
    }
    const auto ring_mask = static_cast<std::uint8_t>(~((1u << chart.label) | (1u << opposite_label(chart.label))));
    for (int f : chart.faces)
      for (int k = 0; k < 3; ++k)
        for (int g : adjacency_.vertex_faces.row(mesh_.F(f, k)))
          if (!frozen_[static_cast<size_t>(g)]) allowed_[static_cast<size_t>(g)] &= ring_mask;
  }

  /// Beyond the thesis: a chart whose PolyCube face is mirrored (its walk turns exactly
  /// backwards) and whose triangles face away from its label on average (area-weighted mean
  /// normal against the label's direction) has the wrong one of its axis' two labels: it takes
  /// the other, kept when the labelling stays valid with fewer defects. (A labelling from
  /// elsewhere with two sides swapped; a mirrored chart that faces its label is dissolved on a
  /// stall instead, dissolve_charts_at_defects.) Returns how many charts were flipped.
  int flip_backward_charts(Branch& branch) const {
    int flipped = 0;
    // After a flip the charts are renumbered: the next candidate is read from the new analysis.
    while (const std::optional<Branch> next = flip_one_backward_chart(branch)) {
      branch = *next;
      ++flipped;
    }
    return flipped;
  }

  std::optional<Branch> flip_one_backward_chart(const Branch& branch) const {
    for (int c : branch.defects.mirrored_charts) {
      const auto& faces = branch.analysis.chart_faces[static_cast<size_t>(c)];
      const int label = branch.analysis.chart_label[static_cast<size_t>(c)];
      if (frozen_[static_cast<size_t>(faces.front())]) continue;
      Vec3 normal = Vec3::Zero();
      for (int f : faces) normal += face_areas_(f) * face_normals_.row(f).transpose();
      if (normal.dot(label_direction(label).transpose()) >= 0.0) continue;
      Branch trial = branch;
      for (int f : faces) trial.labels(f) = opposite_label(label);
      evaluate(trial);
      if (!trial.valid || trial.n_defects() >= branch.n_defects()) continue;
      logger().debug("hill climbing: chart {} ({} triangles) faced away from label {}: flipped, defects {} -> {}", c,
                     faces.size(), label, branch.n_defects(), trial.n_defects());
      return trial;
    }
    return std::nullopt;
  }

  /// Beyond the thesis: a turning point that resists biasing usually sits on a small chart
  /// squeezed between larger ones. On a stall, the smaller chart of each non-monotone
  /// boundary is dissolved into its neighbours (its label forbidden on it, a local re-cut),
  /// as §2.4.2 merges charts with too few boundaries. Returns how many were dissolved.
  int dissolve_charts_at_defects(Branch& branch) {
    std::vector<std::uint8_t> masks = allowed_;
    std::vector<int> seeds;
    std::vector<char> done(static_cast<size_t>(branch.analysis.n_charts()), 0);
    int dissolved = 0;
    // Bars a chart's label on its faces (where another label is left) and seeds the re-cut.
    auto dissolve = [&](int chart) {
      const auto bit = static_cast<std::uint8_t>(1u << branch.analysis.chart_label[static_cast<size_t>(chart)]);
      for (int f : branch.analysis.chart_faces[static_cast<size_t>(chart)]) {
        if ((masks[static_cast<size_t>(f)] & ~bit) == 0) continue;
        masks[static_cast<size_t>(f)] &= static_cast<std::uint8_t>(~bit);
        seeds.push_back(f);
      }
      ++dissolved;
    };
    const auto size = [&](int c) { return branch.analysis.chart_faces[static_cast<size_t>(c)].size(); };
    for (size_t b = 0; b < branch.analysis.boundaries.size(); ++b) {
      if (branch.defects.boundaries[b].count == 0) continue;
      const auto& boundary = branch.analysis.boundaries[b];
      const int chart = size(boundary.chart_a) <= size(boundary.chart_b) ? boundary.chart_a : boundary.chart_b;
      if (done[static_cast<size_t>(chart)]) continue;
      done[static_cast<size_t>(chart)] = 1;
      if (!frozen_[static_cast<size_t>(branch.analysis.chart_faces[static_cast<size_t>(chart)].front())]) dissolve(chart);
    }
    // At each corner of an unembeddable face or corner, the smallest chart there (a mirrored
    // four-sided chart is the smallest at its own corners).
    for (int v : branch.defects.unrealisable_sites) {
      int smallest = -1;
      for (int c : branch.analysis.vertex_charts.row(v))
        if (smallest < 0 || size(c) < size(smallest)) smallest = c;
      if (smallest < 0 || done[static_cast<size_t>(smallest)]) continue;
      done[static_cast<size_t>(smallest)] = 1;
      if (!frozen_[static_cast<size_t>(branch.analysis.chart_faces[static_cast<size_t>(smallest)].front())]) dissolve(smallest);
    }
    // Slivers (see is_sliver) go as well: they carry no structure, only constraints.
    for (int c = 0; c < branch.analysis.n_charts(); ++c) {
      const auto& faces = branch.analysis.chart_faces[static_cast<size_t>(c)];
      if (done[static_cast<size_t>(c)] || frozen_[static_cast<size_t>(faces.front())] || !is_sliver(branch.analysis, c))
        continue;
      done[static_cast<size_t>(c)] = 1;
      dissolve(c);
    }
    if (seeds.empty()) return 0;
    auto region = grow_face_region(mesh_, adjacency_, seeds, 2);
    region.erase(std::remove_if(region.begin(), region.end(), [&](int f) { return frozen_[static_cast<size_t>(f)] != 0; }),
                 region.end());
    relabel_region(problem_, branch.labels, region, nullptr, &masks);
    evaluate(branch);
    if (!branch.valid) {
      repair_validity(mesh_, adjacency_, problem_, branch.labels, allowed_);
      evaluate(branch);
    }
    return dissolved;
  }

  /// Beyond the thesis: when the search stalls, the turning points left often lie on the
  /// boundary of a chart frozen earlier whose neighbour changed since. Thaws the frozen charts
  /// within twice the bias radius of the turning points of `branch`; returns how many.
  /// Releases every frozen chart; returns how many.
  int thaw_all() {
    const int thawed = static_cast<int>(frozen_charts_.size());
    frozen_charts_.clear();
    reimpose_frozen_charts();
    return thawed;
  }

  /// Rebuilds the face masks from the charts still frozen.
  void reimpose_frozen_charts() {
    std::fill(frozen_.begin(), frozen_.end(), 0);
    std::fill(allowed_.begin(), allowed_.end(), kAllLabels);
    for (const auto& chart : frozen_charts_) apply_frozen_chart(chart);
  }

  int thaw_near_defects(const Branch& branch) {
    std::vector<char> near_tp(static_cast<size_t>(mesh_.n_faces()), 0);
    std::vector<int> near;
    for (int v : defect_sites(branch)) {
      near.clear();
      locator_.faces_near(mesh_.vertex(v), 2.0 * radius_, near);
      for (int f : near) near_tp[static_cast<size_t>(f)] = 1;
    }
    std::vector<FrozenChart> kept;
    for (auto& chart : frozen_charts_) {
      const bool touches = std::any_of(chart.faces.begin(), chart.faces.end(), [&](int f) { return near_tp[static_cast<size_t>(f)] != 0; });
      if (!touches) kept.push_back(std::move(chart));
    }
    const int thawed = static_cast<int>(frozen_charts_.size() - kept.size());
    frozen_charts_ = std::move(kept);
    reimpose_frozen_charts();
    return thawed;
  }

  /// Copies the frozen charts into a branch, with the labels their source branch had around
  /// them (so their neighbours stay whole charts, not slivers squeezed in by the ring
  /// constraint), and re-cuts the faces that still break a mask.
  void impose_frozen(Branch& branch, const Labeling& source, const std::vector<int>& surroundings) const {
    for (int f : surroundings) branch.labels(f) = source(f);
    std::vector<int> broken;
    for (int f = 0; f < mesh_.n_faces(); ++f) {
      if (frozen_[static_cast<size_t>(f)]) branch.labels(f) = allowed_label(f);
      if (!(allowed_[static_cast<size_t>(f)] >> branch.labels(f) & 1)) broken.push_back(f);
    }
    if (!broken.empty()) {
      auto region = grow_face_region(mesh_, adjacency_, broken, 2);
      region.erase(std::remove_if(region.begin(), region.end(), [&](int f) { return frozen_[static_cast<size_t>(f)] != 0; }),
                   region.end());
      relabel_region(problem_, branch.labels, region, &branch.bias, &allowed_);
    }
    evaluate(branch);
  }

  /// Area of the charts of `branch` that are good and not frozen yet (the freezing gain).
  double new_good_area(const Branch& branch) const {
    double area = 0.0;
    for (int c = 0; c < branch.analysis.n_charts(); ++c) {
      const auto& faces = branch.analysis.chart_faces[static_cast<size_t>(c)];
      if (frozen_[static_cast<size_t>(faces.front())] || !chart_is_good(branch, c)) continue;
      for (int f : faces) area += face_areas_(f);
    }
    return area;
  }

  /// Fast strategy: freeze the new good charts everywhere. Beyond the thesis: they are taken
  /// from one branch per iteration, the one whose new good charts cover the most area (ties:
  /// the lower branch). Good charts of different branches disagree about their surroundings;
  /// freezing several at once stitches the branches into a patchwork whose seams become
  /// slivers that are trivially "good", get frozen in turn, and shatter the labelling
  /// (measured: 43 -> 267 frozen charts in 13 iterations on the armadillo).
  int freeze_good_charts(std::vector<Branch>& branches) {
    int n_frozen = 0;
    Labeling source = branches[0].labels;
    std::vector<int> new_faces;
    int donor = -1;
    double donor_area = 0.0;
    for (int b = 0; b < kNumBranches; ++b) {
      const double area = new_good_area(branches[static_cast<size_t>(b)]);
      if (area > donor_area) donor_area = area, donor = b;
    }
    if (donor < 0) return 0;
    {
      const Branch& branch = branches[static_cast<size_t>(donor)];
      for (int c = 0; c < branch.analysis.n_charts(); ++c) {
        const auto& faces = branch.analysis.chart_faces[static_cast<size_t>(c)];
        if (frozen_[static_cast<size_t>(faces.front())] || !chart_is_good(branch, c)) continue;
        if (!freeze(branch, c)) continue;
        ++n_frozen;
        // The chart and its surroundings as this branch has them.
        for (int f : grow_face_region(mesh_, adjacency_, faces, kSurroundingRings))
          if (!frozen_[static_cast<size_t>(f)] || std::binary_search(faces.begin(), faces.end(), f)) {
            source(f) = branch.labels(f);
            new_faces.push_back(f);
          }
      }
    }
    if (n_frozen == 0) return 0;
    std::sort(new_faces.begin(), new_faces.end());
    new_faces.erase(std::unique(new_faces.begin(), new_faces.end()), new_faces.end());
    tbb::parallel_for(0, kNumBranches, [&](int b) { impose_frozen(branches[static_cast<size_t>(b)], source, new_faces); });
    return n_frozen;
  }

  /// Restartable strategy: on the first branch (in order) where a chart becomes good or
  /// splits, freeze its good charts and restart every branch from it.
  int restart_on_event(std::vector<Branch>& branches, HillClimbingResult& result) {
    for (int b = 0; b < kNumBranches; ++b) {
      const Branch& branch = branches[static_cast<size_t>(b)];
      int n_frozen = 0;
      for (int c = 0; c < branch.analysis.n_charts(); ++c) {
        const auto& faces = branch.analysis.chart_faces[static_cast<size_t>(c)];
        if (!frozen_[static_cast<size_t>(faces.front())] && chart_is_good(branch, c) && freeze(branch, c)) ++n_frozen;
      }
      const bool split = branch.n_charts > previous_charts_;
      if (n_frozen == 0 && !split) continue;
      previous_charts_ = branch.n_charts;
      const Branch source = branch;
      for (auto& other : branches) other = source;
      ++result.n_restarts;
      return n_frozen;
    }
    return 0;
  }

  int allowed_label(int f) const {
    for (int l = 0; l < kNumLabels; ++l)
      if (allowed_[static_cast<size_t>(f)] == (1u << l)) return l;
    return 0;
  }

  static int find_solved(const std::vector<Branch>& branches) {
    for (int b = 0; b < kNumBranches; ++b)
      if (branches[static_cast<size_t>(b)].solved()) return b;
    return -1;
  }

  /// Valid first, then fewest turning points; ties to the lower branch.
  static int best_branch(const std::vector<Branch>& branches) {
    int best = 0;
    for (int b = 1; b < kNumBranches; ++b)
      if (better(branches[static_cast<size_t>(b)], branches[static_cast<size_t>(best)])) best = b;
    return best;
  }

  const TriMesh& mesh_;
  const geometry::MeshAdjacency& adjacency_;
  const PolycubeEnergy& problem_;
  const HillClimbingOptions& options_;
  double radius_;
  double bias_scale_;  ///< max(1, c / 3): biases in units of the energy's scale
  double max_bias_;
  FaceLocator locator_;
  Eigen::VectorXd face_areas_;
  Eigen::MatrixX3d face_normals_;
  double mean_edge_length_;
  std::vector<std::uint8_t> allowed_;
  std::vector<std::uint8_t> frozen_;
  int previous_charts_ = 0;
  std::vector<FrozenChart> frozen_charts_;
  int n_stalls_ = 0;  ///< stalls of the auto strategy so far
  std::optional<Branch> best_seen_;
  BoundaryStraighteningOptions straightening_;
  BoundaryStraighteningOptions step_straightening_;
};

}  // namespace

HillClimbingResult hill_climb_labeling(const TriMesh& mesh, const geometry::MeshAdjacency& adjacency,
                                       const PolycubeEnergy& problem, const Labeling& initial,
                                       const HillClimbingOptions& options, const ProgressCallback& progress) {
  HillClimber climber(mesh, adjacency, problem, options);
  return climber.run(initial, progress);
}

}  // namespace polyskel::polycut
