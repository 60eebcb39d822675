// The chart figures (tools/plot/remesh_figures.h): CSV parsing, the progression charts and the edge-length
// histogram's bars.
#include "tools/plot/remesh_figures.h"

#include "engine/core/error.h"

#include <gtest/gtest.h>

#include <string>

namespace evenmesh::plot {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

TEST(Csv, ParsesColumnsAndRows) {
  const CsvTable t = parse_csv("a,b , c\r\n1,2.5,-3e2\n\n4, 5 ,6\n", "t.csv");
  ASSERT_EQ(t.columns.size(), 3u);
  EXPECT_EQ(t.columns[1], "b");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][2], -300);
  EXPECT_EQ(t.column("b", "t.csv"), (std::vector<double>{2.5, 5}));
  EXPECT_FALSE(t.find("d"));
  EXPECT_THROW((void)t.column("d", "t.csv"), InputError);
}

TEST(Csv, RefusesMalformedRowsWithTheLine) {
  try {
    (void)parse_csv("a,b\n1,2\n3,x\n", "t.csv");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_csv("a,b\n1,2,3\n", "t.csv"), InputError);
  EXPECT_THROW((void)parse_csv("", "t.csv"), InputError);
}

TEST(Histogram, KnownLengthsGiveTheRightBars) {
  EdgeHistogramInput in;
  // 0.5 and 2.5 are outside [1, 2]; 1.25 twice and 1.75 three times inside: four distinct bins.
  in.lengths = {0.5, 1.25, 1.25, 1.75, 1.75, 1.75, 2.5};
  in.emin = 1;
  in.emax = 2;
  in.bins = 22;  // range [0.4, 2.6] with the 5 % margin: bins of 0.1, edges on 1 and 2
  const std::string svg = edge_histogram_svg(in);
  EXPECT_EQ(count(svg, "class=\"bar\""), 4u);
  EXPECT_EQ(count(svg, "data-count=\"3\""), 1u);
  EXPECT_EQ(count(svg, "data-count=\"2\""), 1u);
  EXPECT_EQ(count(svg, "data-count=\"1\""), 2u);
  EXPECT_EQ(count(svg, "fill=\"#d62728\" data-count"), 2u);  // the two bars outside the interval
  EXPECT_EQ(count(svg, "class=\"refline\""), 2u);            // emin and emax
  EXPECT_NE(svg.find("7 edges, 2 outside [1, 2]"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>"), svg.size() - 7);
  in.emax = 1;
  EXPECT_THROW((void)edge_histogram_svg(in), InputError);
}

TEST(Histogram, SoupEdgesCountOnce) {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<double> l = soup_edge_lengths(s);
  ASSERT_EQ(l.size(), 5u);
  double sum = 0;
  for (const double v : l) sum += v;
  EXPECT_NEAR(sum, 4 + std::sqrt(2.0), 1e-12);
}

TEST(Progression, ChartsShowTheSeriesIntervalAndFinalPoint) {
  ProgressionInput in;
  in.log = parse_csv(
      "iteration,mean,std,short,long,eimin,eimax\n1,2.0,0.5,100,40,1,2\n2,1.6,0.2,10,20,1,2\n"
      "3,1.5,0.1,3,0,1,2\n",
      "log.csv");
  in.emin = 1;
  in.emax = 2;
  in.final_point = FinalPoint{1.5, 0.08, 0, 0};
  const std::string length = progression_length_svg(in);
  EXPECT_EQ(count(length, "class=\"band\""), 1u);  // mean ± std
  EXPECT_NE(length.find("emin = 1"), std::string::npos);
  EXPECT_NE(length.find("emax = 2"), std::string::npos);
  EXPECT_EQ(length.find("stellar interval"), std::string::npos);  // the same as [emin, emax]: not drawn
  const std::string counts = progression_counts_svg(in);
  EXPECT_EQ(count(counts, "class=\"series\""), 2u);       // short and long, each up to its first zero
  EXPECT_EQ(count(counts, "class=\"zero-marker\""), 3u);  // long at iteration 3, both at the final point
  EXPECT_NE(counts.find("post-processing"), std::string::npos);
  const std::string both = progression_svg(in);
  EXPECT_EQ(count(both, "<svg"), 3u);  // the document and its two panels
  ProgressionInput bad;
  bad.log = parse_csv("iteration,mean\n1,2\n", "bad.csv");
  EXPECT_THROW((void)progression_length_svg(bad), InputError);
}

}  // namespace
}  // namespace evenmesh::plot
