// SPDX-License-Identifier: GPL-3.0-or-later
#include "polyskel/skeleton/symmetry_matching.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "polyskel/core/error.h"

namespace polyskel::skeleton {

void RowSampleOptions::validate() const {
  if (!(min_row_angle_deg >= 0.0 && min_row_angle_deg < 90.0))
    throw InvalidInputError(fmt::format("row samples: min_row_angle_deg must be in [0, 90) (got {})", min_row_angle_deg));
  if (!(run_gap_px > 0.0)) throw InvalidInputError("row samples: run_gap_px must be > 0");
  if (!(max_run_px > 0.0)) throw InvalidInputError("row samples: max_run_px must be > 0");
}

void MatchingOptions::validate() const {
  if (!(delta_px > 0.0)) throw InvalidInputError(fmt::format("matching: delta_px must be > 0 (got {})", delta_px));
  if (!(first_link_px >= delta_px)) throw InvalidInputError("matching: first_link_px must be >= delta_px");
  if (min_observations < 2) throw InvalidInputError("matching: min_observations must be >= 2");
}

std::vector<RowSample> row_samples(const ContourSymmetry& symmetry, int view, int height, const RowSampleOptions& o) {
  o.validate();
  const double min_dy = std::sin(o.min_row_angle_deg * M_PI / 180.0);
  struct Slid {
    double column;
    double thickness;
  };
  std::map<int, std::vector<Slid>> rows;
  for (const SymmetryPoint& s : symmetry.points) {
    if (!s.unique || !s.occlusion_free) continue;
    if (std::abs(s.axis.y()) < min_dy) continue;
    const double slope = s.axis.x() / s.axis.y();
    const int r0 = static_cast<int>(std::floor(s.position.y() - 1.5)), r1 = static_cast<int>(std::ceil(s.position.y() + 0.5));
    for (int r = std::max(0, r0); r <= std::min(height - 1, r1); ++r) {
      const double dv = (r + 0.5) - s.position.y();
      if (std::abs(dv) > 1.0) continue;
      rows[r].push_back({s.position.x() + dv * slope, s.thickness_px});
    }
  }
  std::vector<RowSample> out;
  for (auto& [r, pts] : rows) {
    std::sort(pts.begin(), pts.end(), [](const Slid& a, const Slid& b) { return a.column < b.column; });
    std::size_t i = 0;
    while (i < pts.size()) {
      std::size_t j = i + 1;
      while (j < pts.size() && pts[j].column - pts[j - 1].column <= o.run_gap_px) ++j;
      if (pts[j - 1].column - pts[i].column <= o.max_run_px) {
        double c = 0.0, t = 0.0;
        for (std::size_t k = i; k < j; ++k) {
          c += pts[k].column;
          t += pts[k].thickness;
        }
        const double n = static_cast<double>(j - i);
        out.push_back({view, r, c / n, t / n, static_cast<int>(j - i)});
      }
      i = j;
    }
  }
  return out;
}

std::vector<Bundle> match_bundles(const std::vector<RowSample>& samples, const MatchingOptions& o) {
  o.validate();
  // Samples by (view, row).
  int n_views = 0;
  for (const RowSample& s : samples) n_views = std::max(n_views, s.view + 1);
  std::vector<std::map<int, std::vector<int>>> by_view(static_cast<std::size_t>(n_views));
  for (int i = 0; i < static_cast<int>(samples.size()); ++i)
    by_view[static_cast<std::size_t>(samples[static_cast<std::size_t>(i)].view)][samples[static_cast<std::size_t>(i)].row]
        .push_back(i);

  std::vector<Bundle> done;
  std::map<int, std::vector<Bundle>> active;  // row -> bundles whose last sample is in the previous view
  const auto close = [&](Bundle&& b) {
    if (static_cast<int>(b.size()) >= o.min_observations) done.push_back(std::move(b));
  };
  for (int v = 0; v < n_views; ++v) {
    std::map<int, std::vector<Bundle>> next;
    // Rows with bundles but no samples in this view: bundles end.
    for (auto& [row, bundles] : active)
      if (!by_view[static_cast<std::size_t>(v)].count(row))
        for (Bundle& b : bundles) close(std::move(b));
    for (auto& [row, ids] : by_view[static_cast<std::size_t>(v)]) {
      std::vector<Bundle> bundles;
      if (auto it = active.find(row); it != active.end()) bundles = std::move(it->second);
      // Candidate links (bundle, sample, cost), nearest prediction first.
      struct Link {
        double cost;
        int bundle, sample;
      };
      std::vector<Link> links;
      for (int bi = 0; bi < static_cast<int>(bundles.size()); ++bi) {
        const Bundle& b = bundles[static_cast<std::size_t>(bi)];
        const double last = samples[static_cast<std::size_t>(b.back())].column;
        double pred = last, window = o.first_link_px;
        if (b.size() >= 2) {
          pred = 2.0 * last - samples[static_cast<std::size_t>(b[b.size() - 2])].column;
          window = o.delta_px;
        }
        for (int id : ids) {
          const double d = std::abs(samples[static_cast<std::size_t>(id)].column - pred);
          if (d <= window) links.push_back({d, bi, id});
        }
      }
      std::sort(links.begin(), links.end(), [](const Link& a, const Link& b) {
        return a.cost < b.cost || (a.cost == b.cost && (a.bundle < b.bundle || (a.bundle == b.bundle && a.sample < b.sample)));
      });
      std::vector<char> bundle_used(bundles.size(), 0);
      std::map<int, char> sample_used;
      std::vector<Bundle> continued;
      for (const Link& l : links) {
        if (bundle_used[static_cast<std::size_t>(l.bundle)] || sample_used[l.sample]) continue;
        bundle_used[static_cast<std::size_t>(l.bundle)] = 1;
        sample_used[l.sample] = 1;
        Bundle b = std::move(bundles[static_cast<std::size_t>(l.bundle)]);
        b.push_back(l.sample);
        continued.push_back(std::move(b));
      }
      for (std::size_t bi = 0; bi < bundles.size(); ++bi)
        if (!bundle_used[bi]) close(std::move(bundles[bi]));
      for (int id : ids)
        if (!sample_used[id]) continued.push_back(Bundle{id});
      next[row] = std::move(continued);
    }
    active = std::move(next);
  }
  for (auto& [row, bundles] : active)
    for (Bundle& b : bundles) close(std::move(b));
  return done;
}

}  // namespace polyskel::skeleton
