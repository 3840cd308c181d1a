// report.html's structure (data/fit_report.h): the population overview that opens it
// (data/fit_overview.h) and the collapsible capsule sections it links to. The profile figures'
// own tests are FitReport.* in fit_io_test.cc.
#include "data/fit_report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace capfit {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

LawFit Law(FitLaw law, FitStatus status, double alpha, double alpha_error, double aic,
           double gs = kNaN, double gs_error = kNaN) {
  LawFit l;
  l.law = law;
  l.status = status;
  l.alpha = alpha;
  l.alpha_error = alpha_error;
  l.law_parameter = law == FitLaw::kNeoHookean ? kNaN : 1.5;
  l.law_parameter_error = law == FitLaw::kNeoHookean ? kNaN : 0.25;
  l.shear_modulus = gs;
  l.shear_modulus_error = gs_error;
  l.aic = aic;
  l.rms = 0.004;
  return l;
}

// A capsule without profiles (no profile figures): its laws in rank order.
FittedCapsule Capsule(const std::string& id, double size, std::vector<LawFit> laws) {
  FittedCapsule c;
  c.measured.id = id;
  c.fit.id = id;
  c.fit.size = size;
  c.fit.laws = std::move(laws);
  const bool converged = std::any_of(c.fit.laws.begin(), c.fit.laws.end(), [](const LawFit& l) {
    return l.status == FitStatus::kConverged;
  });
  c.fit.status = converged ? FitStatus::kConverged : FitStatus::kNotConverged;
  c.fit.message = converged ? "" : "no law converged";
  return c;
}

// Four capsules: two won by sk (alpha 2 +- 1 % and 4 +- 2 %; the first with G_s 0.05 +- 0.001
// N/m and mr second, 12.5 AIC worse), one by mr (alpha 3 +- 0.5 %), one without a converged law;
// the id of the third carries HTML's specials.
std::vector<FittedCapsule> Batch() {
  return {
      Capsule("c1", 0.8,
              {Law(FitLaw::kSkalak, FitStatus::kConverged, 0.02, 0.01, -100, 0.05, 0.001),
               Law(FitLaw::kMooneyRivlin, FitStatus::kConverged, 0.03, 0.01, -87.5)}),
      Capsule("c2", 0.85, {Law(FitLaw::kSkalak, FitStatus::kConverged, 0.04, 0.02, -90)}),
      Capsule("x<&\"y", 0.9, {Law(FitLaw::kMooneyRivlin, FitStatus::kConverged, 0.03, 0.005, -80)}),
      Capsule("c4", 0.75, {Law(FitLaw::kSkalak, FitStatus::kNoSteadyState, kNaN, kNaN, kNaN)})};
}

FitOptions Options() {
  FitOptions o;
  o.laws = {FitLaw::kSkalak, FitLaw::kMooneyRivlin, FitLaw::kNeoHookean};
  return o;
}

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The text from the first `begin` to the next `end` after it (empty when absent).
std::string Between(const std::string& text, const std::string& begin, const std::string& end) {
  const std::size_t a = text.find(begin);
  if (a == std::string::npos) return "";
  const std::size_t b = text.find(end, a);
  return text.substr(a, b == std::string::npos ? std::string::npos : b + end.size() - a);
}

std::vector<std::string> Matches(const std::string& text, const std::string& pattern) {
  std::vector<std::string> out;
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1]);
  return out;
}

// The overview opens the report, before every capsule section; its table has one row per capsule
// (header aside), in the batch's order, each id a link to a section id that exists.
TEST(FitReportOverview, OneRowPerCapsuleLinkingItsSection) {
  const std::string html = FitReportHtml(Batch(), Options());
  ASSERT_NE(html.find("<section id=\"overview\">"), std::string::npos);
  EXPECT_LT(html.find("<section id=\"overview\">"), html.find("<details"));
  const std::string table = Between(html, "<table class=\"overview\">", "</table>");
  EXPECT_EQ(Count(table, "<tr"), 1 + 4);
  const std::vector<std::string> links = Matches(table, "<a href=\"#([^\"]*)\">");
  const std::vector<std::string> ids = Matches(html, "<details class=\"capsule\" id=\"([^\"]*)\"");
  EXPECT_EQ(links, ids);
  EXPECT_EQ(links.size(), 4u);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), 4u);  // distinct
  // Every marker's link leads to a section too.
  for (const std::string& link : Matches(html, "<a class=\"pt\" href=\"#([^\"]*)\">"))
    EXPECT_NE(std::find(ids.begin(), ids.end(), link), ids.end()) << link;
  // c1's row: best sk, alpha in %, C with its error, dAIC to mr, the second converged law.
  EXPECT_NE(table.find("c1</a></td><td><span style=\"color:#d95f02\">&#9679;</span>&nbsp;sk</td>"
                       "<td>2 &plusmn; 1</td><td>C 1.5 &plusmn; 0.25</td><td>0.05 &plusmn; "
                       "0.001</td><td>12.5 (mr)</td>"),
            std::string::npos)
      << table;
  // c4 has no converged law: dashes and its status.
  EXPECT_NE(table.find("<tr class=\"failed\"><td><a href=\"#capsule-c4\">c4</a></td><td>&ndash;"),
            std::string::npos);
  EXPECT_NE(table.find("not_converged: no law converged"), std::string::npos);
}

// The summary counts the wins of every candidate (nh none) and the capsules without a converged
// law; sk's weighted mean of alpha over c1 and c2 is 2.4 +- 0.8944 %, spread 0.8 %
// (tests/inverse/population_test.cc computes it by hand), its G_s that of c1 alone.
TEST(FitReportOverview, SummaryCountsTheWins) {
  const std::string html = FitReportHtml(Batch(), Options());
  EXPECT_NE(html.find("4 capsules; wins (best law: the lowest AIC of the converged laws): sk 2, "
                      "mr 1, nh 0; no law converged: 1."),
            std::string::npos);
  const std::string population = Between(html, "<table class=\"population\">", "</table>");
  EXPECT_EQ(Count(population, "<tr"), 1 + 2);  // the laws with a win
  EXPECT_NE(population.find("&nbsp;sk</td><td>2</td><td>2.4 &plusmn; 0.8944</td><td>0.8</td>"
                            "<td>2</td><td>0.05 &plusmn; 0.001</td><td>0</td><td>1</td>"),
            std::string::npos)
      << population;
  EXPECT_NE(population.find("&nbsp;mr</td><td>1</td><td>3 &plusmn; 0.5</td>"), std::string::npos);
  // The vote: one bar per candidate law and one for the capsules without a converged law.
  EXPECT_EQ(Count(html, "class=\"vote\""), 4);
}

// One collapsible section per capsule, all closed in a batch (the overview is the index), its
// summary line naming the capsule, its best law and status; a lone capsule's is open.
TEST(FitReportOverview, OneDetailsPerCapsuleClosedInABatch) {
  const std::string html = FitReportHtml(Batch(), Options());
  EXPECT_EQ(Count(html, "<details"), 4);
  EXPECT_EQ(Count(html, "</details>"), 4);
  EXPECT_EQ(Count(html, "<summary>"), 4);
  EXPECT_EQ(Count(html, "\" open>"), 0);
  EXPECT_NE(html.find("<summary><h2>Capsule c2</h2> best law sk, converged</summary>"),
            std::string::npos);
  EXPECT_NE(html.find("<summary><h2>Capsule c4</h2> best law none, not_converged</summary>"),
            std::string::npos);
  const std::string one = FitReportHtml({Batch()[0]}, Options());
  EXPECT_NE(one.find("<details class=\"capsule\" id=\"capsule-c1\" open>"), std::string::npos);
}

// A batch with nothing finished yet (the first write of a run) still has its overview: no
// capsule, no plot of alpha or G_s, the vote at 0, no section.
TEST(FitReportOverview, EmptyBatchHasAnEmptyOverview) {
  const std::string html = FitReportHtml({}, Options());
  EXPECT_NE(html.find("0 capsules; wins (best law: the lowest AIC of the converged laws): sk 0, "
                      "mr 0, nh 0; no law converged: 0."),
            std::string::npos);
  EXPECT_EQ(Count(html, "clip-alpha"), 0);
  EXPECT_EQ(Count(html, "class=\"vote\""), 3);
  EXPECT_EQ(Count(Between(html, "<table class=\"overview\">", "</table>"), "<tr"), 1);
  EXPECT_EQ(Count(html, "<details"), 0);
}

// An id with <, & and " is escaped wherever it is shown (table, summary, tooltip) and written
// as hex in the section id and the links, so that no markup of the data reaches the page; the
// page stays self-contained (no script, no source, links only within it).
TEST(FitReportOverview, SpecialIdIsEscapedAndSafeAsAnAnchor) {
  const std::string html = FitReportHtml(Batch(), Options());
  EXPECT_EQ(Count(html, "x<&"), 0);
  EXPECT_NE(html.find("<a href=\"#capsule-x-3c-26-22y\">x&lt;&amp;&quot;y</a>"), std::string::npos);
  EXPECT_NE(html.find("<details class=\"capsule\" id=\"capsule-x-3c-26-22y\">"), std::string::npos);
  EXPECT_NE(html.find("<h2>Capsule x&lt;&amp;&quot;y</h2>"), std::string::npos);
  EXPECT_NE(html.find("<title>x&lt;&amp;&quot;y: 3 &plusmn; 0.5 %</title>"), std::string::npos);
  EXPECT_EQ(Count(html, "<script"), 0);
  EXPECT_EQ(Count(html, "src="), 0);
  EXPECT_EQ(Count(html, "href=\""), Count(html, "href=\"#"));
}

// The alpha plot has one marker per capsule with a finite alpha (c1, c2, x: c4 has no converged
// law; a converged law without alpha is left out too), the G_s plot one per fitted G_s (c1).
TEST(FitReportOverview, PlotsHaveOneMarkerPerCapsuleWithAValue) {
  std::vector<FittedCapsule> batch = Batch();
  batch.push_back(Capsule("c5", 0.8, {Law(FitLaw::kSkalak, FitStatus::kConverged, kNaN, kNaN, 0)}));
  const std::string html = FitReportHtml(batch, Options());
  const std::string alpha = Between(html, "<clipPath id=\"clip-alpha\">", "</svg>");
  const std::string gs = Between(html, "<clipPath id=\"clip-gs\">", "</svg>");
  EXPECT_EQ(Count(alpha, "<a class=\"pt\""), 3);
  EXPECT_EQ(Count(alpha, "class=\"bar\""), 3);  // each with its error bar
  EXPECT_EQ(Count(gs, "<a class=\"pt\""), 1);
  // Marker shape per law: sk circles (c1, c2), mr squares (x), and one of each in the legend.
  EXPECT_EQ(Count(alpha, "<circle"), 2 + 1);
  EXPECT_EQ(Count(alpha, "width=\"7\""), 1 + 1);
  // Axes labelled with their units.
  EXPECT_NE(alpha.find(">&#945; (%)</text>"), std::string::npos);
  EXPECT_NE(alpha.find(">a / R</text>"), std::string::npos);
  EXPECT_NE(gs.find("(N/m)</text>"), std::string::npos);

  // Without a fitted G_s, a sentence instead of the plot.
  batch.erase(batch.begin());
  const std::string no_gs = FitReportHtml(batch, Options());
  EXPECT_EQ(Count(no_gs, "clip-gs"), 0);
  EXPECT_NE(no_gs.find("No capsule has a fitted G<sub>s</sub>"), std::string::npos);
}

// The descriptor figures of a capsule (the paper's figures 11 and 12): three plots (Lx, Lfr, Cr)
// each with the measured profiles' descriptors (here two spheres of radius 0.8 R, front pole
// first, at eps 0.05 and 0.1) as circles and the model curve as one path through its 3 steady
// points; the caption says where the continuation ended and why.
TEST(FitReport, DescriptorFiguresShowTheProfilesAndTheModelCurve) {
  FittedCapsule c = Batch()[1];
  Eigen::Matrix2Xd sphere(2, 41);
  for (int i = 0; i <= 40; ++i)
    sphere.col(i) << 0.8 * std::cos(M_PI * i / 40), 0.8 * std::sin(M_PI * i / 40);
  LawFit& best = c.fit.laws[0];
  for (double eps : {0.05, 0.1}) {
    MeasuredProfile m;
    m.name = "p" + std::to_string(c.measured.profiles.size());
    m.points = sphere;
    c.measured.profiles.push_back(m);
    ProfileFit p;
    p.name = m.name;
    p.eps = eps;
    best.profiles.push_back(p);
  }
  c.fit.curve.eps = Eigen::VectorXd{{0.04, 0.08, 0.12}};
  c.fit.curve.Lx = Eigen::VectorXd{{1.6, 1.62, 1.65}};
  c.fit.curve.Ly = Eigen::VectorXd{{1.6, 1.58, 1.56}};
  c.fit.curve.Lfr = Eigen::VectorXd{{1.6, 1.55, 1.52}};
  c.fit.curve.Cr = Eigen::VectorXd{{1.2, -0.3, -0.8}};
  c.fit.curve.failure = SolveFailure::kFold;
  c.fit.curve.failed_eps = 0.16;
  const std::string html = FitReportHtml({c}, Options());
  const std::string section = Between(html, "<details", "</details>");
  for (const char* label : {">x</tspan> (R)</text>", ">fr</tspan> (R)</text>",
                            ">r</tspan> (1/R)</text>"})
    EXPECT_EQ(Count(section, label), 1) << label;
  EXPECT_EQ(Count(section, "r=\"3.5\" fill=\"none\" stroke=\"#c00\""), 3 * 2);
  const std::regex curve("<path d=\"M[-0-9.e]+,[-0-9.e]+L[-0-9.e]+,[-0-9.e]+L[-0-9.e]+,[-0-9.e]+\" "
                         "fill=\"none\" stroke=\"#d95f02\"");  // sk's colour
  EXPECT_EQ(std::distance(std::sregex_iterator(section.begin(), section.end(), curve),
                          std::sregex_iterator()),
            3);
  EXPECT_NE(section.find("ended before &epsilon; = 0.16 (fold)"), std::string::npos);
}

}  // namespace
}  // namespace capfit
