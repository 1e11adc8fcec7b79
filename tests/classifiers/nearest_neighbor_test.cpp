#include "classifiers/nearest_neighbor.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "classifier_test_data.hpp"
#include "classifiers/metrics.hpp"

namespace centrist::classifiers {
namespace {

TEST(NearestNeighbor, HandComputedScoresUnderBothMetrics) {
  RowMatrixXf X(4, 2);
  X << 0, 0,  //
      4, 0,   //
      0, 3,   //
      5, 5;
  const std::vector<int> labels{0, 1, 1, 2};
  NearestNeighbor euclid;
  euclid.train(X, labels, 3);
  const float q[2] = {1, 1};
  const Eigen::VectorXf s = euclid.scores(q);
  EXPECT_FLOAT_EQ(s(0), -std::sqrt(2.0f));
  EXPECT_FLOAT_EQ(s(1), -std::sqrt(5.0f));  // (0, 3) is nearer than (4, 0)
  EXPECT_FLOAT_EQ(s(2), -std::sqrt(32.0f));
  EXPECT_EQ(euclid.predict(q), 0);
  EXPECT_EQ(euclid.nearest(q), 0);

  NearestNeighbor hik(NearestNeighborParams{NeighborMetric::hik, FeatureScaling::none});
  hik.train(X, labels, 3);
  const float r[2] = {3, 2};
  const Eigen::VectorXf h = hik.scores(r);
  EXPECT_EQ(h(0), 0.0f);
  EXPECT_EQ(h(1), 3.0f);  // max(min(3,4) + 0, 0 + min(2,3)) = 3
  EXPECT_EQ(h(2), 5.0f);
  EXPECT_EQ(hik.predict(r), 2);
}

TEST(NearestNeighbor, ClassifiesBlobsWithAndWithoutScaling) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  for (FeatureScaling s : {FeatureScaling::none, FeatureScaling::unit_range}) {
    NearestNeighbor nn(NearestNeighborParams{NeighborMetric::euclidean, s});
    nn.train(train.X, train.labels, 4);
    EXPECT_EQ(ConfusionMatrix(train.labels, nn.predict_all(train.X), 4).overall_accuracy(), 1.0);
    EXPECT_GT(ConfusionMatrix(test.labels, nn.predict_all(test.X), 4).mean_per_class_accuracy(), 0.6);
  }
  EXPECT_EQ(neighbor_metric_from_string("hik"), NeighborMetric::hik);
  EXPECT_THROW(neighbor_metric_from_string("cosine"), std::invalid_argument);
}

// score_all scores blocks of Classifier::kScoreBlock rows over tiles of the
// training samples; it must give exactly what scores() gives row by row.
TEST(NearestNeighbor, BatchScoresEqualRowScores) {
  SyntheticData train, test;
  test::small_blobs(train, test);
  RowMatrixXf queries(3 * test.X.rows(), test.X.cols());
  queries << test.X, 0.5f * test.X, train.X.topRows(test.X.rows());
  ASSERT_GT(queries.rows(), 2 * Classifier::kScoreBlock);  // several blocks, the last one partial
  ASSERT_NE(queries.rows() % Classifier::kScoreBlock, 0);
  for (NeighborMetric m : {NeighborMetric::euclidean, NeighborMetric::hik}) {
    for (FeatureScaling s : {FeatureScaling::none, FeatureScaling::unit_range}) {
      NearestNeighbor nn(NearestNeighborParams{m, s});
      nn.train(train.X, train.labels, 4);
      const RowMatrixXf all = nn.score_all(queries);
      for (Eigen::Index i = 0; i < queries.rows(); ++i) {
        ASSERT_EQ(Eigen::VectorXf(all.row(i).transpose()), nn.scores(queries.row(i).data())) << "row " << i;
      }
    }
  }
}

}  // namespace
}  // namespace centrist::classifiers
