/* Approach rules of convex polyhedra (goals/PolyhedronApproachRules.cpp). */
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/ApproachRules.h"
#include "../polyhedra.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    struct PolyCase
    {
        const char *name;
        std::vector<Eigen::Vector3d> vertices;
    };

    std::vector<PolyCase> polyCases()
    {
        return {{"hex_prism", ompl_grasp_test::prismVertices(6, 0.035, 0.12)},
                {"wedge", ompl_grasp_test::wedgeVertices(0.06, 0.1, 0.1)},
                {"pyramid_frustum", ompl_grasp_test::frustumVertices(0.07, 0.04, 0.1)},
                {"random_hull", ompl_grasp_test::randomHullPoints(40, 0.04, 3)},
                {"box", ompl_grasp_test::boxCorners(0.07, 0.05, 0.12)}};
    }

    /* Where the ray from the origin of X_OG along its z enters the polyhedron (infinity: it misses). */
    double rayDistance(const ConvexPolyhedronPrimitive &p, const Eigen::Isometry3d &X_OG)
    {
        double t = 0.0;
        return p.rayEntry(X_OG.translation(), X_OG.linear().col(2), t) ? t : std::numeric_limits<double>::infinity();
    }
}  // namespace

TEST(PolyhedronRules, CandidatesMeetTheSurfaceAtTheStandoffAndFitTheHand)
{
    for (const PolyCase &c : polyCases())
    {
        SCOPED_TRACE(c.name);
        auto poly = std::make_shared<ConvexPolyhedronPrimitive>(c.vertices);
        const ApproachRules rules(poly);
        ASSERT_EQ(rules.rules().size(), 5u);
        EXPECT_EQ(rules.rules()[0].name, "polyhedron_face");
        EXPECT_EQ(rules.rules()[2].name, "polyhedron_opposite_faces");
        EXPECT_FALSE(rules.empty());
        const double standoff = rules.options().standoff, aperture = rules.options().hand->aperture;
        ASSERT_FALSE(rules.candidates().empty());
        for (const ApproachCandidate &cand : rules.candidates())
        {
            EXPECT_NEAR(rayDistance(*poly, cand.X_OG), standoff, 1e-9) << "rule " << cand.rule;
            EXPECT_TRUE(cand.X_OG.linear().isUnitary(1e-12));
            EXPECT_GT(poly->signedDistance(cand.X_OG.translation()), 0.0);
            if (cand.rule <= 1)  // along a face's normal: the origin is the stand-off from the surface
            {
                EXPECT_NEAR(poly->signedDistance(cand.X_OG.translation()), standoff, 1e-9);
            }
            if (cand.spread == spread::twoOpposingOne)
            {
                EXPECT_LE(cand.width, aperture + 1e-12) << "rule " << cand.rule;
            }
        }
        // samples: deterministic, in front of the object (the rules onto edges come nearer to the faces beside
        // them), the ray from the origin entering within the stand-off and the tilt
        ompl::RNG a(11), b(11);
        for (int i = 0; i < 300; ++i)
        {
            const ApproachCandidate s = rules.sample(a), t = rules.sample(b);
            ASSERT_GE(s.rule, 0);
            EXPECT_TRUE(s.X_OG.isApprox(t.X_OG, 0.0));
            EXPECT_GT(poly->signedDistance(s.X_OG.translation()), (s.rule <= 1 ? 0.8 : 0.3) * standoff)
                << "rule " << s.rule;
            EXPECT_LT(rayDistance(*poly, s.X_OG), 1.5 * standoff) << "rule " << s.rule;
        }
    }
}

TEST(PolyhedronRules, ABoxGivenAsCornersGetsTheBoxGrips)
{
    // the face rule closes across each face's shorter side, as the box rules do
    const auto poly = std::make_shared<ConvexPolyhedronPrimitive>(ompl_grasp_test::boxCorners(0.07, 0.05, 0.12));
    const ApproachRules polyRules(poly), boxRules(Primitive::create(ShapeSpec(ShapeType::Box, {0.07, 0.05, 0.12})));
    std::vector<double> polyWidths, boxWidths;
    for (const auto &c : polyRules.candidates())
        if (c.rule == 0)
            polyWidths.push_back(c.width);
    for (const auto &c : boxRules.candidates())
        if (c.rule == 0)
            boxWidths.push_back(c.width);
    std::sort(polyWidths.begin(), polyWidths.end());
    std::sort(boxWidths.begin(), boxWidths.end());
    ASSERT_EQ(polyWidths.size(), boxWidths.size());
    for (std::size_t i = 0; i < polyWidths.size(); ++i)
        EXPECT_NEAR(polyWidths[i], boxWidths[i], 1e-12);
    // opposite faces: the 0.05 and 0.07 pairs fit the hand, the 0.12 pair does not
    for (const auto &c : polyRules.candidates())
    {
        if (c.rule == 2)
        {
            EXPECT_TRUE(std::abs(c.width - 0.05) < 1e-9 || std::abs(c.width - 0.07) < 1e-9) << c.width;
        }
    }
}

TEST(PolyhedronRules, AHexagonalPrismIsGrippedAcrossItsFlatsAndItsCapsAreRound)
{
    const auto hex = std::make_shared<ConvexPolyhedronPrimitive>(ompl_grasp_test::prismVertices(6, 0.035, 0.12));
    ApproachOptions o;
    o.circlePreshapeWeight = 1.0;
    const ApproachRules rules(hex, o);
    const double acrossFlats = 0.035 * std::sqrt(3.0);
    std::size_t opposite = 0, round = 0;
    for (const auto &c : rules.candidates())
    {
        if (c.rule == 2)
        {
            ++opposite;
            EXPECT_NEAR(c.width, acrossFlats, 1e-9);
            EXPECT_LT(std::abs(c.X_OG.linear().col(0).z()), 1e-12);  // closing across a pair of flats
        }
        if (c.rule == 4)
        {
            ++round;
            EXPECT_EQ(c.spread, spread::circle);
            EXPECT_NEAR(std::abs(c.X_OG.linear().col(2).z()), 1.0, 1e-12);  // onto a cap
        }
    }
    EXPECT_EQ(opposite, 3u * 8u * 2u);  // 3 pairs of flats, 8 azimuths about their normal, both signs
    EXPECT_EQ(round, 2u * 4u);
    EXPECT_GT(rules.rules()[4].weight, 0.0);
    // Miller's weights by default; circlePreshapeWeight 0 keeps the circle preshape out while a spread-0 rule is
    // feasible
    EXPECT_EQ(ApproachRules(hex).rules()[4].weight, rules.rules()[4].weight);
    ApproachOptions lowered;
    lowered.circlePreshapeWeight = 0.0;
    EXPECT_EQ(ApproachRules(hex, lowered).rules()[4].weight, 0.0);
}

TEST(PolyhedronRules, TooWideForTheHandHasNoRule)
{
    const ApproachRules rules(std::make_shared<ConvexPolyhedronPrimitive>(ompl_grasp_test::boxCorners(0.2, 0.2, 0.2)));
    EXPECT_TRUE(rules.empty());
    ompl::RNG rng(1);
    EXPECT_EQ(rules.sample(rng).rule, -1);
}
