// End to end: capfit synth's rendered pictures of a model capsule (inverse/synth.h,
// data/capsule_image.h: R = 100 px, lines 2 px wide, blur 1.5 px, noise 2% of the contrast), read
// by data/image_io.h and measured by capfit extract's pipeline (data/extract.h), against the true
// outline in truth.json (the centre line of the drawn edge, moved by each frame's offset).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "data/extract.h"
#include "data/image_io.h"
#include "inverse/synth.h"
#include "tests/temp_dir.h"

namespace capfit {
namespace {

double DistanceToPolygon(const Eigen::Vector2d& q, const Eigen::Matrix2Xd& polygon) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < polygon.cols(); ++k) {
    const Eigen::Vector2d a = polygon.col(k), b = polygon.col((k + 1) % polygon.cols());
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - q).norm());
  }
  return best;
}

// Renders one capsule (Sk C 1 by default; alpha 3%, a/R 0.8) at eps in `format` into dir;
// returns truth.json.
nlohmann::json Render(SynthFormat format, const std::string& dir, double eps = 0.04,
                      const MembraneLaw& law = MakeLaw(LawFamily::kSkalak, 1.0)) {
  SynthOptions o;
  o.capsule.law = law;
  o.capsule.alpha = 0.03;
  o.capsule.size = 0.8;
  o.eps = {eps};
  o.preset = "fast";
  o.format = format;
  o.image.render.noise = 0.02;
  o.image.frame_step = 0.2;
  o.out = dir;
  const SynthResult r = Synthesize(o);
  EXPECT_EQ(r.status, SynthStatus::kOk) << r.message;
  std::ifstream in(dir + "/truth.json");
  return nlohmann::json::parse(in);
}

// The worst frame's RMS distance from the extracted outline to the true one, px. Each frame's
// sigma, the edge noise measured from the outline alone, is that RMS to within 25% (the renderer's
// line centres are exact, so the distance to the truth is the noise; 25% is the spread of the
// frames' estimates, about 10%, with margin).
double WorstRms(const nlohmann::json& truth, const std::string& dir, const ExtractOptions& options,
                ExtractResult* result) {
  const nlohmann::json& profile = truth["profiles"][0];
  const std::vector<double> x = profile["outline_px"]["x"], y = profile["outline_px"]["y"];
  const FrameReadResult frames = ReadFrames({dir + "/" + profile["file"].get<std::string>()});
  EXPECT_TRUE(frames.ok()) << frames.message;
  *result = ExtractCapsule(frames.frames, frames.names, options);
  EXPECT_TRUE(result->ok()) << result->message;
  double worst = 0;
  for (std::size_t f = 0; f < result->frames.size(); ++f) {
    const OutlineResult& o = result->frames[f].outline;
    EXPECT_TRUE(o.ok()) << result->frames[f].name << ": " << o.message;
    if (!o.ok()) continue;
    Eigen::Matrix2Xd true_curve(2, x.size());
    const double offset = profile["frames"][f]["x_offset_px"];
    for (std::size_t k = 0; k < x.size(); ++k) true_curve.col(k) << x[k] + offset, y[k];
    double sum = 0;
    for (Eigen::Index k = 0; k < o.points.cols(); ++k)
      sum += std::pow(DistanceToPolygon(o.points.col(k), true_curve), 2);
    const double rms = std::sqrt(sum / o.points.cols());
    std::printf("%s: outline RMS %.4f px to the true curve, sigma %.4f px\n",
                result->frames[f].name.c_str(), rms, o.sigma_px);
    EXPECT_NEAR(o.sigma_px, rms, 0.25 * rms) << result->frames[f].name;
    for (Eigen::Index k = 0; k < o.points.cols(); ++k)  // no gap: the points about 1 px apart
      EXPECT_LT((o.points.col(k) - o.points.col((k + 1) % o.points.cols())).norm(), 2.0)
          << result->frames[f].name << " point " << k;
    worst = std::max(worst, rms);
  }
  return worst;
}

// One picture: the axial median is its background. The 0.2 px RMS and 0.1% of R (the
// renderer's line centres are exact; the edge noise is ~0.1 px per point).
TEST(ExtractSynth, PictureOutlineAndTube) {
  ScopedTempDir dir("extract_synth");
  const nlohmann::json truth = Render(SynthFormat::kPng, dir.path());
  ExtractResult r;
  EXPECT_LT(WorstRms(truth, dir.path(), {}, &r), 0.2);
  EXPECT_NEAR(r.tube.radius_px, 100.0, 0.1);
}

// A video of 5 frames 20 px apart: the capsule moves less than its length, so the frames' median
// keeps part of it and the automatic choice falls back to each frame's axial median. MJPG at
// quality 100 moves grey levels by a few 1/255: still well within 0.2 px.
TEST(ExtractSynth, VideoOutlinesAndSteadyShape) {
  ScopedTempDir dir("extract_synth");
  const nlohmann::json truth = Render(SynthFormat::kVideo, dir.path());
  ExtractResult r;
  EXPECT_LT(WorstRms(truth, dir.path(), {}, &r), 0.2);
  EXPECT_NE(r.background.find("median along the axis"), std::string::npos) << r.background;
  EXPECT_EQ(r.accepted, 5);
  EXPECT_TRUE(r.steady.steady()) << r.steady.message;
}

// A parachute (ES A 2 at eps 0.12, past its transition: a concave rear with a rim of radius about
// 7 px): its rim's points are the outline's too, not outliers of a smoothing that cuts the rim,
// so the outline has no gap (the loader refuses one) and lies within the 0.2 px.
TEST(ExtractSynth, ParachuteRimIsPartOfTheOutline) {
  ScopedTempDir dir("extract_synth");
  const nlohmann::json truth =
      Render(SynthFormat::kPng, dir.path(), 0.12, MakeLaw(LawFamily::kEvansSkalak, 2.0));
  ExtractResult r;
  EXPECT_LT(WorstRms(truth, dir.path(), {}, &r), 0.2);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_LE(r.frames[0].outline.dropped, 5) << r.frames[0].outline.BriefReport();
}

}  // namespace
}  // namespace capfit
