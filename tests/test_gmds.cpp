// SPDX-License-Identifier: MPL-2.0
#include "isosym/geodesic.hpp"
#include "isosym/gmds.hpp"
#include "isosym/sampling.hpp"
#include "isosym/shapes.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <memory>
#include <vector>

using namespace isosym;

namespace {

// Fixture: the pentapus's samples, and as GMDS start the images of its 72° turn with every image
// pushed two rings away along the mesh (the same neighbour rank each time, so the start is
// far from the exact turn but deterministic).
class Gmds : public ::testing::Test {
 protected:
  void SetUp() override {
    PentapusOptions po;
    po.target_vertices = 2500;
    const GeneratedShape shape = make_pentapus(po);
    mesh = std::make_unique<TriMesh>(shape.V, shape.F);
    solver = std::make_unique<GeodesicSolver>(*mesh);
    cache = std::make_unique<DistanceMapCache>(*solver);
    fps = farthest_point_samples(*solver, 48);
    const std::vector<int>& turn = shape.symmetries.at(1);
    const auto& off = mesh->vv_offsets();
    const auto& nb = mesh->vertex_neighbors();
    for (int s : fps.samples) {
      int v = turn[s];
      for (int ring = 0; ring < 2; ++ring) v = nb[off[v] + (off[v + 1] - off[v]) / 2];
      start.push_back(vertex_point(*mesh, v));
    }
    plain.tolerance = 0;
  }
  double distortion(const std::vector<SurfacePoint>& images) { return mean_image_distortion(*cache, fps.D, images); }
  GmdsResult refine(const GmdsOptions& options) { return refine_gmds(*cache, fps.D, start, {}, options); }

  std::unique_ptr<TriMesh> mesh;
  std::unique_ptr<GeodesicSolver> solver;
  std::unique_ptr<DistanceMapCache> cache;
  FarthestPointSamples fps;
  std::vector<SurfacePoint> start;
  GmdsOptions plain;  // no early stop
};

void expect_monotone(const GmdsResult& r) {
  for (size_t i = 1; i < r.stress.size(); ++i) EXPECT_LE(r.stress[i], r.stress[i - 1]) << "step " << i;
}

}  // namespace

TEST_F(Gmds, StressNeverRisesAndFallsFromAPerturbedSymmetry) {
  const GmdsResult r = refine(plain);
  ASSERT_GE(r.stress.size(), 2u);
  expect_monotone(r);
  EXPECT_LT(r.stress.back(), 0.5 * r.stress.front());
  EXPECT_LT(distortion(r.images), distortion(start));
}

TEST_F(Gmds, OverRelaxedStepsSettleFurtherInTheSameNumberOfSteps) {
  // The majorisation step is exact for Euclidean distances and short on a curved surface;
  // letting it grow to 4 times (SymmetryOptions::gmds_settle_step_scale) gets further in 10
  // steps, and the stress is still monotone.
  plain.max_iterations = 10;
  GmdsOptions relaxed = plain;
  relaxed.max_step_scale = 4.0;
  const GmdsResult a = refine(plain);
  const GmdsResult b = refine(relaxed);
  expect_monotone(b);
  EXPECT_LT(b.stress.back(), 0.5 * a.stress.back());  // measured: 0.018 against 0.053
  EXPECT_LT(distortion(b.images), distortion(a.images));
}

TEST_F(Gmds, StressAndStepsDoNotDependOnTheThreadCount) {
  // Each point's share of the stress is summed in point order, whatever thread computed it:
  // the same stresses to the last bit, and the same images, on 1, 2 and 3 threads.
  plain.max_iterations = 8;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const GmdsResult one = refine(plain);
  for (int t : {2, 3}) {
    omp_set_num_threads(t);
    const GmdsResult many = refine(plain);
    ASSERT_EQ(many.stress.size(), one.stress.size()) << t << " threads";
    for (size_t i = 0; i < one.stress.size(); ++i) EXPECT_EQ(many.stress[i], one.stress[i]) << t << " threads, step " << i;
    for (size_t i = 0; i < one.images.size(); ++i) {
      EXPECT_EQ(many.images[i].face, one.images[i].face) << t << " threads, image " << i;
      EXPECT_EQ(many.images[i].bary, one.images[i].bary) << t << " threads, image " << i;
    }
  }
  omp_set_num_threads(threads);
}

TEST_F(Gmds, KeepGoingEndsTheStepsWhereItSaysAndChangesNothingBefore) {
  // keep_going sees every step that lowered the stress, in order; answering false after the
  // third ends the refinement there, with the images a three-step refinement has.
  plain.max_iterations = 10;
  std::vector<int> seen;
  GmdsOptions stopping = plain;
  stopping.keep_going = [&seen](const std::vector<SurfacePoint>& images, int steps) {
    EXPECT_EQ(images.size(), 48u);
    seen.push_back(steps);
    return steps < 3;
  };
  const GmdsResult stopped = refine(stopping);
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(stopped.iterations, 3);
  EXPECT_EQ(stopped.stress.size(), 4u);
  GmdsOptions three = plain;
  three.max_iterations = 3;
  const GmdsResult reference = refine(three);
  ASSERT_EQ(reference.iterations, 3);
  for (size_t i = 0; i < reference.images.size(); ++i) {
    EXPECT_EQ(stopped.images[i].face, reference.images[i].face) << i;
    EXPECT_EQ(stopped.images[i].bary, reference.images[i].bary) << i;
  }
  // Always true: the same steps as with no callback at all.
  GmdsOptions always = plain;
  always.keep_going = [](const std::vector<SurfacePoint>&, int) { return true; };
  EXPECT_EQ(refine(always).stress, refine(plain).stress);
}
