#include <humanpt/psvs/scenes.hpp>

#include <algorithm>
#include <random>
#include <stdexcept>

namespace humanpt {

const std::vector<SceneCondition>& all_conditions() {
  static const std::vector<SceneCondition> all{SceneCondition::Nominal,     SceneCondition::Tilt45,
                                               SceneCondition::SameRow,     SceneCondition::Border,
                                               SceneCondition::LowContrast, SceneCondition::Clutter,
                                               SceneCondition::Defocus,     SceneCondition::Glare,
                                               SceneCondition::LitBackground, SceneCondition::Partial};
  return all;
}

const char* to_string(SceneCondition c) {
  switch (c) {
    case SceneCondition::Nominal: return "nominal";
    case SceneCondition::Tilt45: return "tilt45";
    case SceneCondition::SameRow: return "same_row";
    case SceneCondition::Border: return "border";
    case SceneCondition::LowContrast: return "low_contrast";
    case SceneCondition::Clutter: return "clutter";
    case SceneCondition::Defocus: return "defocus";
    case SceneCondition::Glare: return "glare";
    case SceneCondition::LitBackground: return "lit_background";
    case SceneCondition::Partial: return "partial";
  }
  return "?";
}

SceneCondition condition_from_string(const std::string& name) {
  std::string list;
  for (auto c : all_conditions()) {
    if (name == to_string(c)) return c;
    list += std::string(list.empty() ? "" : ", ") + to_string(c);
  }
  throw std::invalid_argument("unknown scene condition \"" + name + "\" (expected one of: " + list + ")");
}

namespace {

// Pose of the TOB facing the camera (w along +z, light face along -z), then tilted by `tilt` about an
// in-plane axis at angle `axis_angle`, rotated by `spin` about its normal, at `centre`.
Pose tob_pose(const Vec3& centre, double spin, double tilt, double axis_angle) {
  Pose p = Pose::Identity();
  const Vec3 axis(std::cos(axis_angle), std::sin(axis_angle), 0);
  p.linear() = Eigen::AngleAxisd(tilt, axis).toRotationMatrix() * rot_z(spin);
  p.translation() = centre;
  return p;
}

bool all_inside(const PsvsModel& m, const std::vector<Disc>& discs, double margin_px) {
  const auto& p = m.params();
  for (const auto& d : discs) {
    const auto s = m.project(d.centre_mm);
    if (!s) return false;
    for (const Vec2& q : {s->right, s->left})
      if (q.x() < margin_px || q.y() < margin_px || q.x() > p.image_width - 1 - margin_px ||
          q.y() > p.image_height - 1 - margin_px)
        return false;
  }
  return true;
}

double min_border_distance_px(const PsvsModel& m, const std::vector<Disc>& discs) {
  const auto& p = m.params();
  double best = 1e9;
  for (const auto& d : discs) {
    const auto s = *m.project(d.centre_mm);
    for (const Vec2& q : {s.right, s.left})
      best = std::min({best, q.x(), q.y(), p.image_width - 1 - q.x(), p.image_height - 1 - q.y()});
  }
  return best;
}

bool streak_hits_discs(const PsvsModel& m, const std::vector<Disc>& discs, const Streak& st) {
  const Vec2 d = st.to_px - st.from_px;
  for (const auto& disc : discs) {
    const auto s = *m.project(disc.centre_mm);
    for (const Vec2& q : {s.right, s.left}) {
      const double t = std::clamp((q - st.from_px).dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((st.from_px + t * d - q).norm() < 12.0 + st.width_px) return true;
    }
  }
  return false;
}

// The six blob centres (right and left view of each disc) and their image radii: the disc's radius at
// its depth in that view, 2% over (a tilted disc's image is an ellipse with that semi-major axis), px.
struct BlobTruth {
  Vec2 centre_px;
  double radius_px;
};

std::vector<BlobTruth> blob_truths(const PsvsModel& m, const std::vector<Disc>& discs) {
  std::vector<BlobTruth> blobs;
  for (const auto& d : discs) {
    const auto s = *m.project(d.centre_mm);
    const double depth_r = d.centre_mm.z() - m.right_centre().z(), depth_l = d.centre_mm.z() - m.left_centre().z();
    blobs.push_back({s.right, 1.02 * m.params().au * 0.5 * d.diameter_mm / depth_r});
    blobs.push_back({s.left, 1.02 * m.au_left() * 0.5 * d.diameter_mm / depth_l});
  }
  return blobs;
}

double distance_to_segment_px(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

Scene make_scene(SceneCondition condition, const PsvsModel& model, const TobLayout& layout,
                 const RenderOptions& base, std::uint64_t seed, int index) {
  std::mt19937_64 rng(seed * 1000003ull + static_cast<std::uint64_t>(index) * 7919ull +
                      static_cast<std::uint64_t>(condition) * 104729ull);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  Scene s;
  s.condition = condition;
  s.seed = seed;
  s.render = base;
  s.render.noise_sigma = 2.0;
  s.render.blur_sigma_px = uni(0.3, 0.7);
  s.render.seed = seed * 31 + static_cast<std::uint64_t>(index);

  const auto& mp = model.params();
  const double diag_deg = 1.0;  // keeps the TOB's orientation generic
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double z = uni(550, 750);
    double tilt = deg2rad(uni(0, 45)), axis = uni(-kPi, kPi), spin = uni(-kPi, kPi);
    // Field of view of the right view around the optical axis; keep both views inside.
    const double half_w = 0.5 * mp.image_width / mp.au * (z + mp.b_mm / 2);
    const double half_h = 0.5 * mp.image_height / mp.av * (z + mp.b_mm / 2);
    Vec3 c(uni(-0.6, 0.6) * half_w, uni(-0.8, 0.8) * half_h, z);
    switch (condition) {
      case SceneCondition::Tilt45: tilt = deg2rad(uni(40, 45)); break;
      case SceneCondition::SameRow: {
        // B - C lies along the G frame's v axis: map v onto the camera x axis, tilt about x only.
        spin = kPi / 2 + deg2rad(uni(-diag_deg, diag_deg)) * 0.01;
        axis = 0;
        tilt = deg2rad(uni(-45, 45));
        break;
      }
      case SceneCondition::Border: c.x() = uni(-1.0, 1.0) * half_w; c.y() = uni(-1.0, 1.0) * half_h; break;
      case SceneCondition::LowContrast:
        s.render.source_grey = uni(45, 70);
        s.render.background_grey = uni(15, 40);
        s.render.vignetting = uni(0.3, 0.5);
        s.render.background_gradient = Vec2(uni(-0.03, 0.03), uni(-0.03, 0.03));
        break;
      case SceneCondition::Clutter:
        s.render.hot_pixel_count = 60;
        s.render.speck_count = 25;
        s.render.streaks = {Streak{Vec2(uni(0, mp.image_width), uni(0, mp.image_height)),
                                   Vec2(uni(0, mp.image_width), uni(0, mp.image_height)), uni(1.0, 2.5),
                                   uni(120, 220)}};
        break;
      case SceneCondition::Defocus: s.render.blur_sigma_px = uni(1.2, 2.0); break;
      default: break;
    }
    s.cTg = tob_pose(c, spin, tilt, axis);
    s.discs = tob_discs(layout, s.cTg);
    // A streak across a disc destroys that blob (an occlusion, tested separately): keep it clear.
    if (condition == SceneCondition::Clutter && streak_hits_discs(model, s.discs, s.render.streaks[0])) continue;
    if (condition == SceneCondition::Glare || condition == SceneCondition::LitBackground) {
      // Glare: a saturated band or a bright patch whose edge passes 1-3 px from one blob's edge (their
      // blurred rims join at a threshold just above the background) and which covers much of that
      // blob's threshold block; clear of the other blobs by 1 px. Lit background: a wide region behind
      // the TOB whose edges cross no disc (each blob lies on it or off it, 2 px clear), one blob at
      // least on it.
      const auto blobs = blob_truths(model, s.discs);
      const BlobTruth& bk = blobs[static_cast<std::size_t>(rng() % blobs.size())];
      const double angle = uni(-kPi, kPi);
      const Vec2 across(std::cos(angle), std::sin(angle)), along(-across.y(), across.x());
      Streak st;
      bool ok = true;
      if (condition == SceneCondition::Glare) {
        const bool band = rng() % 2 == 0;
        st.width_px = band ? uni(40, 160) : uni(30, 100);
        st.grey = band ? 255 : uni(160, 255);
        const double length = band ? uni(150, 500) : 0;
        const Vec2 mid = bk.centre_px + (bk.radius_px + uni(1.0, 3.0) + 0.5 * st.width_px) * across;
        st.from_px = mid - 0.5 * length * along, st.to_px = mid + 0.5 * length * along;
        for (const BlobTruth& b : blobs)
          ok = ok && distance_to_segment_px(b.centre_px, st.from_px, st.to_px) >= 0.5 * st.width_px + b.radius_px + 0.99;
      } else {
        st.behind_sources = true;
        st.width_px = uni(60, 200);
        st.grey = uni(90, 170);
        const double length = uni(300, 1200);
        const Vec2 mid = bk.centre_px + uni(-0.35, 0.35) * st.width_px * across;
        st.from_px = mid - 0.5 * length * along, st.to_px = mid + 0.5 * length * along;
        for (const BlobTruth& b : blobs) {
          const double d = distance_to_segment_px(b.centre_px, st.from_px, st.to_px);
          ok = ok && (d <= 0.5 * st.width_px - b.radius_px - 2 || d >= 0.5 * st.width_px + b.radius_px + 2);
        }
        ok = ok && distance_to_segment_px(bk.centre_px, st.from_px, st.to_px) <= 0.5 * st.width_px - bk.radius_px - 2;
      }
      if (!ok) continue;
      s.render.streaks = {st};
    }
    // Discs at least 12 px from the border (border condition: between 5 and 12 px).
    if (condition == SceneCondition::Border) {
      if (!all_inside(model, s.discs, 5.0)) continue;
      if (min_border_distance_px(model, s.discs) > 12.0) continue;
    } else if (!all_inside(model, s.discs, 12.0)) {
      continue;
    }
    break;
  }
  if (condition == SceneCondition::Partial) {
    const int hidden = 1 + static_cast<int>(rng() % 2);
    std::vector<int> order{0, 1, 2};
    std::shuffle(order.begin(), order.end(), rng);
    for (int h = 0; h < hidden; ++h) {
      s.lit[static_cast<std::size_t>(order[static_cast<std::size_t>(h)])] = false;
      s.discs[static_cast<std::size_t>(order[static_cast<std::size_t>(h)])].brightness = 0;
    }
  }
  return s;
}

}  // namespace humanpt
