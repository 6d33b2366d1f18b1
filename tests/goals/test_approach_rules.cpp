#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/ApproachRules.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/validity/BarrettHand.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    constexpr double kPi = 3.14159265358979323846;

    struct RulesCase
    {
        std::string name;
        ShapeType type;
        std::vector<double> dimensions;
    };

    std::ostream &operator<<(std::ostream &os, const RulesCase &c)
    {
        return os << c.name;
    }

    PrimitivePtr makePrimitive(ShapeType type, std::vector<double> dims)
    {
        ShapeSpec spec;
        spec.type = type;
        spec.dimensions = std::move(dims);
        return Primitive::create(spec);
    }

    void expectProperRotation(const Eigen::Matrix3d &R)
    {
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    }

    /* The ray from the origin of X_OG along +z first meets the surface after exactly `standoff`. With a convex
       shape the signed distance along the ray is convex, so "first" follows from f(standoff - eps) > 0. */
    void expectRayHitsAtStandoff(const Primitive &p, const ApproachCandidate &c)
    {
        const Eigen::Vector3d o = c.X_OG.translation(), z = c.X_OG.linear().col(2);
        EXPECT_LT(std::abs(p.signedDistance(o + c.standoff * z)), 1e-9) << "target not on the surface";
        if (c.standoff > 0.0)
        {
            EXPECT_GT(p.signedDistance(o), 0.0);
            EXPECT_GT(p.signedDistance(o + (c.standoff - 1e-7) * z), 0.0) << "the ray enters the shape earlier";
        }
    }

    double angleBetween(const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        return std::atan2(a.cross(b).norm(), a.dot(b));
    }

    class ApproachRulesTest : public ::testing::TestWithParam<RulesCase>
    {
    protected:
        PrimitivePtr primitive() const
        {
            return makePrimitive(GetParam().type, GetParam().dimensions);
        }
    };

    TEST_P(ApproachRulesTest, BaseCandidatesApproachAlongTheNormal)
    {
        const auto p = primitive();
        const ApproachRules rules(p);
        ASSERT_FALSE(rules.empty());
        ASSERT_FALSE(rules.candidates().empty());
        std::size_t total = 0;
        for (const auto &info : rules.rules())
        {
            EXPECT_EQ(info.feasible, info.candidateCount > 0) << info.name;
            total += info.candidateCount;
        }
        EXPECT_EQ(total, rules.candidates().size());
        int lastRule = 0;
        for (const ApproachCandidate &c : rules.candidates())
        {
            ASSERT_GE(c.rule, lastRule) << "candidates are grouped by rule";
            ASSERT_LT(c.rule, static_cast<int>(rules.rules().size()));
            lastRule = c.rule;
            expectProperRotation(c.X_OG.linear());
            EXPECT_EQ(c.standoff, 0.08);
            EXPECT_EQ(c.spread, rules.rules()[c.rule].spread);
            expectRayHitsAtStandoff(*p, c);
            // along the normal: the origin is exactly `standoff` from the shape
            EXPECT_NEAR(p->signedDistance(c.X_OG.translation()), c.standoff, 1e-9) << rules.rules()[c.rule].name;
            const Eigen::Vector3d z = c.X_OG.linear().col(2);
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * z;
            EXPECT_LT((z + p->outwardNormal(target)).norm(), 1e-9) << rules.rules()[c.rule].name;
        }
    }

    TEST_P(ApproachRulesTest, SamplesHitTheObjectWithinTheJitter)
    {
        const auto p = primitive();
        const ApproachRules rules(p);
        const ApproachOptions &o = rules.options();
        ompl::RNG rng(3);
        for (int i = 0; i < 2000; ++i)
        {
            const ApproachCandidate c = rules.sample(rng);
            ASSERT_GE(c.rule, 0);
            ASSERT_TRUE(rules.rules()[c.rule].feasible);
            expectProperRotation(c.X_OG.linear());
            EXPECT_EQ(c.spread, rules.rules()[c.rule].spread);
            expectRayHitsAtStandoff(*p, c);
            const double sd = p->signedDistance(c.X_OG.translation());
            EXPECT_LE(sd, c.standoff + 1e-9);
            EXPECT_GT(sd, c.standoff * std::cos(o.maxTilt) - 1e-9);
            const Eigen::Vector3d z = c.X_OG.linear().col(2);
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * z;
            EXPECT_LE(angleBetween(z, -p->outwardNormal(target)), o.maxTilt + 1e-9) << rules.rules()[c.rule].name;
        }
    }

    TEST_P(ApproachRulesTest, SamplingIsDeterministic)
    {
        const ApproachRules rules(primitive());
        ompl::RNG a(5), b(5), c(6);
        bool anyDifferent = false;
        for (int i = 0; i < 200; ++i)
        {
            const ApproachCandidate ca = rules.sample(a), cb = rules.sample(b), cc = rules.sample(c);
            EXPECT_EQ(ca.X_OG.matrix(), cb.X_OG.matrix());
            EXPECT_EQ(ca.rule, cb.rule);
            EXPECT_EQ(ca.spread, cb.spread);
            anyDifferent = anyDifferent || !(ca.X_OG.matrix() == cc.X_OG.matrix());
        }
        EXPECT_TRUE(anyDifferent);
    }

    TEST_P(ApproachRulesTest, RuleFrequenciesFollowWeights)
    {
        const ApproachRules rules(primitive());
        const int n = 20000;
        std::vector<int> counts(rules.rules().size(), 0);
        ompl::RNG rng(8);
        for (int i = 0; i < n; ++i)
            ++counts[rules.sample(rng).rule];
        double total = 0.0;
        for (const auto &info : rules.rules())
            total += info.feasible ? info.weight : 0.0;
        for (std::size_t r = 0; r < counts.size(); ++r)
        {
            const double expected = rules.rules()[r].feasible ? rules.rules()[r].weight / total : 0.0;
            const double sigma = std::sqrt(expected * (1.0 - expected) / n);
            EXPECT_NEAR(static_cast<double>(counts[r]) / n, expected, 5.0 * sigma + 1e-12) << rules.rules()[r].name;
        }
    }

    INSTANTIATE_TEST_SUITE_P(GraspableShapes, ApproachRulesTest,
                             ::testing::Values(RulesCase{"sphere", ShapeType::Sphere, {0.04}},
                                               RulesCase{"ellipsoid", ShapeType::Ellipsoid, {0.06, 0.04, 0.03}},
                                               RulesCase{"box", ShapeType::Box, {0.07, 0.05, 0.12}},
                                               RulesCase{"cube", ShapeType::Box, {0.07, 0.07, 0.07}},
                                               RulesCase{"cylinder_can", ShapeType::Cylinder, {0.12, 0.03}},
                                               RulesCase{"capsule", ShapeType::Capsule, {0.1, 0.03}},
                                               RulesCase{"cone", ShapeType::Cone, {0.1, 0.04}},
                                               RulesCase{"truncated_cone", ShapeType::TruncatedCone, {0.1, 0.04, 0.02}},
                                               RulesCase{
                                                   "truncated_cone_apex", ShapeType::TruncatedCone, {0.1, 0.04, 0.0}},
                                               RulesCase{"cone_wide_base", ShapeType::Cone, {0.2, 0.15}}),
                             [](const ::testing::TestParamInfo<RulesCase> &info) { return info.param.name; });

    // ------------------------------------------------------------------------------------ per-shape rules

    TEST(ApproachRulesShapes, CylinderSideGraspsHaveYAlongTheAxis)
    {
        const double h = 0.12, r = 0.03;
        const ApproachRules rules(std::make_shared<CylinderPrimitive>(h, r));
        ASSERT_EQ(rules.rules().size(), 5u);
        EXPECT_EQ(rules.rules()[0].name, "cylinder_side");
        EXPECT_EQ(rules.rules()[1].name, "cylinder_bottom_cap");
        EXPECT_EQ(rules.rules()[2].name, "cylinder_top_cap");
        EXPECT_EQ(rules.rules()[3].name, "cylinder_bottom_cap_pinch");
        EXPECT_EQ(rules.rules()[4].name, "cylinder_top_cap_pinch");
        EXPECT_EQ(rules.rules()[0].candidateCount, 8u * 3u * 2u);
        EXPECT_EQ(rules.rules()[1].candidateCount, 4u);
        // the cap pinches: the caps' approaches with the spread-0 hand, any roll, low weight
        for (std::size_t k : {3u, 4u})
        {
            EXPECT_EQ(rules.rules()[k].spread, spread::twoOpposingOne);
            EXPECT_TRUE(rules.rules()[k].anyRoll);
            EXPECT_TRUE(rules.rules()[k].feasible);
            EXPECT_EQ(rules.rules()[k].weight, 0.2);
            EXPECT_EQ(rules.rules()[k].candidateCount, 4u);
        }
        ApproachOptions noPinch;
        noPinch.capPinchWeight = 0.0;
        const ApproachRules without(std::make_shared<CylinderPrimitive>(h, r), noPinch);
        EXPECT_EQ(without.rules()[4].weight, 0.0);
        ompl::RNG pinchRng(5);
        for (int i = 0; i < 300; ++i)
            EXPECT_LT(without.sample(pinchRng).rule, 3);
        // cones and frusta have no cap pinch (their slanted sides squeeze out of a top pinch)
        EXPECT_EQ(ApproachRules(std::make_shared<ConePrimitive>(0.1, 0.04)).rules().size(), 3u);
        std::set<long> heights;
        for (const auto &c : rules.candidates())
        {
            const Eigen::Matrix3d R = c.X_OG.linear();
            const Eigen::Vector3d o = c.X_OG.translation();
            if (c.rule == 0)
            {
                EXPECT_NEAR(std::abs(R.col(1).dot(Eigen::Vector3d::UnitZ())), 1.0, 1e-12);
                EXPECT_NEAR(R.col(2).z(), 0.0, 1e-12);
                // z points at the axis: the horizontal ray through o hits the axis
                EXPECT_NEAR(o.x() * R(1, 2) - o.y() * R(0, 2), 0.0, 1e-12);
                EXPECT_LT(o.x() * R(0, 2) + o.y() * R(1, 2), 0.0);
                EXPECT_EQ(c.spread, spread::twoOpposingOne);
                EXPECT_LE(std::abs(o.z()), 0.5 * h - 0.01 + 1e-12);
                heights.insert(std::lround(o.z() * 1e6));
            }
            else
            {
                // caps: 1 bottom, 2 top (circle preshape); 3 bottom, 4 top (cap pinch, spread 0)
                const bool bottom = c.rule == 1 || c.rule == 3;
                EXPECT_NEAR(std::abs(R(2, 2)), 1.0, 1e-12);
                EXPECT_EQ(c.spread, c.rule <= 2 ? spread::circle : spread::twoOpposingOne);
                EXPECT_NEAR(o.z(), bottom ? -0.5 * h - 0.08 : 0.5 * h + 0.08, 1e-12);
                EXPECT_NEAR(R(2, 2), bottom ? 1.0 : -1.0, 1e-12);
            }
        }
        EXPECT_EQ(heights.size(), 3u);

        // without tilt and roll jitter every sampled side grasp keeps y exactly along the axis
        ApproachOptions o;
        o.maxTilt = 0.0;
        o.maxRoll = 0.0;
        const ApproachRules exact(std::make_shared<CylinderPrimitive>(h, r), o);
        ompl::RNG rng(1);
        int side = 0;
        for (int i = 0; i < 500; ++i)
        {
            const ApproachCandidate c = exact.sample(rng);
            if (c.rule != 0)
                continue;
            ++side;
            EXPECT_NEAR(std::abs(c.X_OG.linear().col(1).z()), 1.0, 1e-12);
        }
        EXPECT_GT(side, 100);
        // with the default jitter y stays within tilt + roll of the axis
        ompl::RNG rng2(2);
        for (int i = 0; i < 500; ++i)
        {
            const ApproachCandidate c = rules.sample(rng2);
            if (c.rule == 0)
            {
                EXPECT_LE(std::acos(std::min(1.0, std::abs(c.X_OG.linear().col(1).z()))),
                          rules.options().maxTilt + rules.options().maxRoll + 1e-9);
            }
        }
    }

    TEST(ApproachRulesShapes, SphereDirectionsPassThroughTheCentre)
    {
        for (int count : {6, 14, 26})
        {
            ApproachOptions o;
            o.directionCount = count;
            o.maxTilt = 0.0;
            const ApproachRules rules(std::make_shared<SpherePrimitive>(0.04), o);
            ASSERT_EQ(rules.rules().size(), 2u);
            ASSERT_EQ(rules.candidates().size(), 3 * static_cast<std::size_t>(count));
            EXPECT_EQ(rules.rules()[0].name, "sphere_directions");
            EXPECT_EQ(rules.rules()[1].name, "sphere_two_opposing_one");
            EXPECT_TRUE(rules.rules()[0].anyRoll);
            EXPECT_FALSE(rules.rules()[1].anyRoll);
            EXPECT_EQ(rules.rules()[0].candidateCount, static_cast<std::size_t>(count));
            EXPECT_EQ(rules.rules()[1].candidateCount, 2 * static_cast<std::size_t>(count));  // and flipped
            for (const auto &c : rules.candidates())
            {
                // two-opposing-one from the side: the F1/F2 pair (G y) stacked along O z, closing in O's x-y plane
                const Eigen::Matrix3d R = c.X_OG.linear();
                if (c.rule == 1 && std::abs(R.col(2).z()) < 1e-9)
                {
                    EXPECT_NEAR(std::abs(R.col(1).z()), 1.0, 1e-12);
                }
            }
            for (const auto &c : rules.candidates())
            {
                EXPECT_LT(c.X_OG.translation().cross(c.X_OG.linear().col(2)).norm(), 1e-12);
                EXPECT_NEAR(c.X_OG.translation().norm(), 0.12, 1e-12);
                EXPECT_EQ(c.spread, c.rule == 0 ? spread::circle : spread::twoOpposingOne);
            }
            ompl::RNG rng(4);
            for (int i = 0; i < 100; ++i)
            {
                const ApproachCandidate c = rules.sample(rng);
                EXPECT_LT(c.X_OG.translation().cross(c.X_OG.linear().col(2)).norm(), 1e-12);
            }
        }
    }

    TEST(ApproachRulesShapes, BoxFingersCloseAcrossTheShorterSide)
    {
        const Eigen::Vector3d size(0.07, 0.05, 0.12);
        ApproachOptions wide;
        wide.maxAperture = 0.18;  // every face fits both rules (the hand's 0.081 m would drop the long sides)
        const ApproachRules rules(std::make_shared<BoxPrimitive>(size.x(), size.y(), size.z()), wide);
        EXPECT_EQ(rules.rules()[0].name, "box_face_short_side");
        EXPECT_EQ(rules.rules()[1].name, "box_face_long_side");
        EXPECT_LT(rules.rules()[1].weight, rules.rules()[0].weight);
        EXPECT_EQ(rules.rules()[0].candidateCount, 12u);
        EXPECT_EQ(rules.rules()[1].candidateCount, 12u);
        for (const auto &c : rules.candidates())
        {
            const Eigen::Matrix3d R = c.X_OG.linear();
            int axis;
            R.col(2).cwiseAbs().maxCoeff(&axis);
            EXPECT_NEAR(std::abs(R(axis, 2)), 1.0, 1e-12);
            const int j = (axis + 1) % 3, k = (axis + 2) % 3;
            const int shorter = size[j] <= size[k] ? j : k, longer = shorter == j ? k : j;
            EXPECT_NEAR(std::abs(R(c.rule == 0 ? shorter : longer, 0)), 1.0, 1e-12);
            // target at the face centre
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * R.col(2);
            EXPECT_NEAR(target[j], 0.0, 1e-12);
            EXPECT_NEAR(target[k], 0.0, 1e-12);
        }
        // sampled targets keep the edge margin
        ompl::RNG rng(9);
        const Eigen::Vector3d h = 0.5 * size;
        for (int i = 0; i < 1000; ++i)
        {
            const ApproachCandidate c = rules.sample(rng);
            const Eigen::Vector3d z = c.X_OG.linear().col(2);
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * z;
            int axis;
            (target.cwiseAbs() - h).maxCoeff(&axis);
            for (int a = 0; a < 3; ++a)
                if (a != axis)
                {
                    EXPECT_LE(std::abs(target[a]), h[a] - 0.01 + 1e-12);
                }
        }
    }

    TEST(ApproachRulesShapes, WideBoxFacesAreSkipped)
    {
        ApproachOptions wide;
        wide.maxAperture = 0.18;  // an explicit aperture for every rule
        const ApproachRules rules(std::make_shared<BoxPrimitive>(0.25, 0.1, 0.3), wide);
        EXPECT_TRUE(rules.rules()[0].feasible);
        EXPECT_FALSE(rules.rules()[1].feasible);   // longer sides 0.3 and 0.25 exceed 0.18
        EXPECT_EQ(rules.candidates().size(), 8u);  // faces +-x and +-z, two rolls each
        for (const auto &c : rules.candidates())
            EXPECT_NEAR(c.X_OG.linear()(1, 2), 0.0, 1e-12) << "no approach along y (short side 0.25)";
        ompl::RNG rng(1);
        for (int i = 0; i < 200; ++i)
            EXPECT_EQ(rules.sample(rng).rule, 0);
        // with the hand's own aperture (0.081 m) only the 0.1 m side is too wide as well: no face fits
        EXPECT_TRUE(ApproachRules(std::make_shared<BoxPrimitive>(0.25, 0.1, 0.3)).empty());
        const ApproachRules handSized(std::make_shared<BoxPrimitive>(0.25, 0.08, 0.3));
        EXPECT_TRUE(handSized.rules()[0].feasible);
        EXPECT_FALSE(handSized.rules()[1].feasible);
        EXPECT_EQ(handSized.candidates().size(), 8u);  // faces +-x and +-z across the 0.08 m side
    }

    TEST(ApproachRulesShapes, TooWideObjectsHaveNoCandidates)
    {
        const std::vector<PrimitivePtr> wide = {std::make_shared<CylinderPrimitive>(0.3, 0.1),
                                                std::make_shared<SpherePrimitive>(0.1),
                                                std::make_shared<CapsulePrimitive>(0.2, 0.1),
                                                std::make_shared<BoxPrimitive>(0.2, 0.19, 0.3),
                                                std::make_shared<EllipsoidPrimitive>(0.2, 0.3, 0.25),
                                                std::make_shared<TruncatedConePrimitive>(0.1, 0.1, 0.12)};
        for (const auto &p : wide)
        {
            const ApproachRules rules(p);
            EXPECT_TRUE(rules.empty()) << p->describe();
            EXPECT_TRUE(rules.candidates().empty()) << p->describe();
            ompl::RNG rng(1);
            const ApproachCandidate c = rules.sample(rng);
            EXPECT_EQ(c.rule, -1);
            EXPECT_TRUE(c.X_OG.isApprox(Eigen::Isometry3d::Identity()));
        }
        // a wide cone keeps the narrow part of its side and the apex, but not the base; the side's fingers on the
        // approach tilted by the half-angle straddle the local diameter / cos^2 of it, within the hand's aperture
        const double h = 0.3, R = 0.12;
        const ApproachRules cone(std::make_shared<ConePrimitive>(h, R));
        EXPECT_TRUE(cone.rules()[0].feasible);
        EXPECT_FALSE(cone.rules()[1].feasible);
        EXPECT_TRUE(cone.rules()[2].feasible);
        const double cos2 = h * h / (h * h + R * R), aperture = HandGeometry().aperture;
        for (const auto &c : cone.candidates())
        {
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * c.X_OG.linear().col(2);
            if (c.rule == 0)
            {
                EXPECT_LE(2.0 * std::hypot(target.x(), target.y()) / cos2, aperture + 1e-12);
            }
        }
        ompl::RNG rng(2);
        for (int i = 0; i < 500; ++i)
        {
            const ApproachCandidate c = cone.sample(rng);
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * c.X_OG.linear().col(2);
            if (c.rule == 0)
            {
                EXPECT_LE(2.0 * std::hypot(target.x(), target.y()) / cos2, aperture + 1e-12);
            }
        }
    }

    TEST(ApproachRulesShapes, ConeSideIsPerpendicularToTheSlant)
    {
        const double h = 0.1, R = 0.04;
        const ApproachRules rules(std::make_shared<ConePrimitive>(h, R));
        EXPECT_EQ(rules.rules()[0].name, "cone_side");
        EXPECT_EQ(rules.rules()[1].name, "cone_base");
        EXPECT_EQ(rules.rules()[2].name, "cone_apex");
        int apex = 0;
        for (const auto &c : rules.candidates())
        {
            const Eigen::Matrix3d Rg = c.X_OG.linear();
            const Eigen::Vector3d o = c.X_OG.translation();
            const Eigen::Vector3d target = o + c.standoff * Rg.col(2);
            if (c.rule == 0)
            {
                const double rho = std::hypot(target.x(), target.y());
                const Eigen::Vector3d u(target.x() / rho, target.y() / rho, 0.0);
                const Eigen::Vector3d generatrix = (-R * u + h * Eigen::Vector3d::UnitZ()).normalized();
                EXPECT_NEAR(Rg.col(2).dot(generatrix), 0.0, 1e-12);
                EXPECT_NEAR(std::abs(Rg.col(1).dot(generatrix)), 1.0, 1e-12);
                EXPECT_LT(Rg.col(2).dot(u), 0.0);  // toward the axis
                EXPECT_LT(Rg.col(2).z(), 0.0);     // tilted down, perpendicular to the slant
                EXPECT_NEAR(Rg.col(2).dot(-(h * u + R * Eigen::Vector3d::UnitZ()).normalized()), 1.0, 1e-12);
            }
            else if (c.rule == 1)
            {
                EXPECT_NEAR(Rg(2, 2), 1.0, 1e-12);
            }
            else
            {
                ++apex;
                EXPECT_LT((target - Eigen::Vector3d(0.0, 0.0, 0.5 * h)).norm(), 1e-12);
                EXPECT_NEAR(Rg(2, 2), -1.0, 1e-12);
                EXPECT_EQ(c.spread, spread::circle);
            }
        }
        EXPECT_EQ(apex, 4);
    }

    TEST(ApproachRulesShapes, TruncatedConeRuleNames)
    {
        const ApproachRules f(std::make_shared<TruncatedConePrimitive>(0.1, 0.04, 0.02));
        EXPECT_EQ(f.rules()[0].name, "truncated_cone_side");
        EXPECT_EQ(f.rules()[1].name, "truncated_cone_bottom_cap");
        EXPECT_EQ(f.rules()[2].name, "truncated_cone_top_cap");
        const ApproachRules a(std::make_shared<TruncatedConePrimitive>(0.1, 0.04, 0.0));
        EXPECT_EQ(a.rules()[2].name, "truncated_cone_apex");
    }

    TEST(ApproachRulesShapes, CapsuleSideAndEnds)
    {
        const double l = 0.1, r = 0.03;
        const ApproachRules rules(std::make_shared<CapsulePrimitive>(l, r));
        EXPECT_EQ(rules.rules()[0].name, "capsule_side");
        EXPECT_EQ(rules.rules()[1].name, "capsule_ends");
        EXPECT_EQ(rules.rules()[1].candidateCount, 18u);  // 9 of the 26 directions per hemisphere
        for (const auto &c : rules.candidates())
        {
            const Eigen::Matrix3d R = c.X_OG.linear();
            const Eigen::Vector3d o = c.X_OG.translation();
            if (c.rule == 0)
            {
                EXPECT_NEAR(std::abs(R(2, 1)), 1.0, 1e-12);
            }
            else
            {
                const Eigen::Vector3d centre(0.0, 0.0, o.z() > 0 ? 0.5 * l : -0.5 * l);
                EXPECT_LT((o - centre).cross(R.col(2)).norm(), 1e-12) << "through the hemisphere centre";
                EXPECT_GT(std::abs((o + c.standoff * R.col(2)).z()), 0.5 * l);
                EXPECT_EQ(c.spread, spread::circle);
            }
        }
    }

    TEST(ApproachRulesShapes, EllipsoidPrincipalAxesCloseAcrossTheShorterAxis)
    {
        const Eigen::Vector3d e(0.3, 0.2, 0.05);
        ApproachOptions wide;
        wide.maxAperture = 0.18;
        const ApproachRules rules(std::make_shared<EllipsoidPrimitive>(e.x(), e.y(), e.z()), wide);
        EXPECT_EQ(rules.rules()[0].name, "ellipsoid_principal_axes");
        EXPECT_EQ(rules.rules()[1].name, "ellipsoid_surface_normals");
        EXPECT_EQ(rules.rules()[0].candidateCount, 8u);  // +-x, +-y (across z); +-z would need 0.4 m
        for (const auto &c : rules.candidates())
        {
            if (c.rule != 0)
                continue;
            const Eigen::Matrix3d R = c.X_OG.linear();
            EXPECT_NEAR(R(2, 2), 0.0, 1e-12);
            EXPECT_NEAR(std::abs(R(2, 0)), 1.0, 1e-12) << "G x along the z axis (semi-axis 0.05)";
        }
        ApproachOptions six;
        six.directionCount = 6;
        const ApproachRules noNormals(std::make_shared<EllipsoidPrimitive>(0.06, 0.04, 0.03), six);
        EXPECT_FALSE(noNormals.rules()[1].feasible);
        EXPECT_EQ(noNormals.candidates().size(), 12u);
    }

    TEST(ApproachRulesShapes, RuleWeightsAndZeroStandoff)
    {
        ApproachOptions o;
        o.ruleWeights = {1.0, 0.0, 0.0, 0.0, 0.0};
        o.standoff = 0.0;
        const auto p = std::make_shared<CylinderPrimitive>(0.12, 0.03);
        const ApproachRules rules(p, o);
        EXPECT_EQ(rules.rules()[1].weight, 0.0);
        EXPECT_EQ(rules.rules()[1].candidateCount, 4u);  // weights only affect sampling
        ompl::RNG rng(3);
        for (int i = 0; i < 300; ++i)
        {
            const ApproachCandidate c = rules.sample(rng);
            EXPECT_EQ(c.rule, 0);
            EXPECT_LT(std::abs(p->signedDistance(c.X_OG.translation())), 1e-9);
        }
    }

    // ------------------------------------------------------------------------------------ bad input

    TEST(ApproachRulesErrors, BadOptionsThrow)
    {
        const auto p = std::make_shared<CylinderPrimitive>(0.12, 0.03);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        auto expectBad = [&](auto mutate, const std::string &pattern)
        {
            ApproachOptions o;
            mutate(o);
            EXPECT_ERROR_MATCHES(ApproachRules(p, o), pattern);
            EXPECT_ERROR_MATCHES(o.validate(), pattern);
        };
        expectBad([](ApproachOptions &o) { o.standoff = std::numeric_limits<double>::infinity(); },
                  "ApproachOptions.standoff must be finite");
        expectBad([&](ApproachOptions &o) { o.standoff = nan; }, "ApproachOptions.standoff");
        expectBad([](ApproachOptions &o) { o.maxClosingTurn = -0.1; },
                  "ApproachOptions.maxClosingTurn must be >= 0");
        expectBad([&](ApproachOptions &o) { o.maxClosingTurn = nan; }, "ApproachOptions.maxClosingTurn");
        expectBad([](ApproachOptions &o) { o.standoffClearance = -0.01; },
                  "ApproachOptions.standoffClearance must be finite and >= 0");
        expectBad([](ApproachOptions &o) { o.maxAperture = -0.01; },
                  "ApproachOptions.maxAperture must be finite and >= 0");
        expectBad([&](ApproachOptions &o) { o.fingerClearance = nan; }, "ApproachOptions.fingerClearance");
        expectBad([](ApproachOptions &o) { o.hand = HandGeometry(); o.hand->aperture = 0.0; },
                  "ApproachOptions.hand: HandGeometry.aperture must be finite and > 0");
        expectBad([](ApproachOptions &o) { o.hand = HandGeometry(); o.hand->circleAperture = -1.0; },
                  "ApproachOptions.hand: HandGeometry.circleAperture must be finite and >= 0");
        expectBad([](ApproachOptions &o) { o.hand = HandGeometry(); o.hand->circleMinWidth = -1.0; },
                  "ApproachOptions.hand: HandGeometry.circleMinWidth must be finite and >= 0");
        expectBad([](ApproachOptions &o) { o.hand = HandGeometry(); o.hand->fingerLength = 0.05; },
                  "ApproachOptions.hand: HandGeometry.fingerLength must be >= fingertipReach");
        expectBad([](ApproachOptions &o) { o.directionCount = 8; },
                  "ApproachOptions.directionCount must be 6, 14 or 26, got 8");
        expectBad([](ApproachOptions &o) { o.sideAzimuths = 0; }, "ApproachOptions.sideAzimuths");
        expectBad([](ApproachOptions &o) { o.sideLevels = -2; }, "ApproachOptions.sideLevels");
        expectBad([](ApproachOptions &o) { o.edgeMargin = -1.0; }, "ApproachOptions.edgeMargin");
        expectBad([](ApproachOptions &o) { o.maxSurfaceOffset = std::numeric_limits<double>::infinity(); },
                  "ApproachOptions.maxSurfaceOffset");
        expectBad([](ApproachOptions &o) { o.maxTilt = 0.5 * kPi; }, "ApproachOptions.maxTilt must be < pi/2");
        expectBad([](ApproachOptions &o) { o.maxTilt = -0.1; }, "ApproachOptions.maxTilt");
        expectBad([](ApproachOptions &o) { o.maxRoll = 4.0; }, "ApproachOptions.maxRoll must be <= pi");
        expectBad([&](ApproachOptions &o) { o.ruleWeights = {1.0, nan, 1.0, 1.0, 1.0}; },
                  "ApproachOptions.ruleWeights\\[1\\]");
        expectBad([](ApproachOptions &o) { o.ruleWeights = {1.0, -1.0, 1.0, 1.0, 1.0}; },
                  "ApproachOptions.ruleWeights\\[1\\]");
        expectBad([](ApproachOptions &o) { o.capPinchWeight = -0.5; }, "ApproachOptions.capPinchWeight");
        expectBad([&](ApproachOptions &o) { o.capPinchWeight = nan; }, "ApproachOptions.capPinchWeight");

        ApproachOptions wrongSize;
        wrongSize.ruleWeights = {1.0, 1.0};
        EXPECT_ERROR_MATCHES(ApproachRules(p, wrongSize), "cylinder has 5 rules, got 2 weights");
        ApproachOptions zero;
        zero.ruleWeights = {0.0, 0.0, 0.0, 0.0, 0.0};
        EXPECT_ERROR_MATCHES(ApproachRules(p, zero), "every feasible rule of the cylinder has weight 0");
        // zero weights are fine when only an infeasible rule would have had weight
        ApproachOptions wideZero;
        wideZero.ruleWeights = {0.0, 0.0};
        EXPECT_NO_THROW(ApproachRules(std::make_shared<BoxPrimitive>(0.2, 0.2, 0.2), wideZero));

        EXPECT_ERROR_MATCHES(ApproachRules(nullptr), "ApproachRules: primitive is null");
    }
}  // namespace

TEST(ApproachRulesShapes, CirclePreshapeWeightScalesTheCircleRules)
{
    const auto can = Primitive::create({ShapeType::Cylinder, {0.12, 0.03}});
    const ApproachRules byDefault(can);  // Miller's weights
    ASSERT_EQ(byDefault.rules().size(), 5u);
    EXPECT_EQ(byDefault.rules()[0].weight, 2.0);  // side
    EXPECT_EQ(byDefault.rules()[1].weight, 0.5);  // caps: circle preshape
    EXPECT_EQ(byDefault.rules()[2].weight, 0.5);
    EXPECT_EQ(byDefault.rules()[3].weight, 0.2);  // cap pinches: spread 0, not scaled
    EXPECT_EQ(byDefault.rules()[4].weight, 0.2);
    ApproachOptions lowered;
    lowered.circlePreshapeWeight = 0.0;
    const ApproachRules spreadZeroOnly(can, lowered);
    EXPECT_EQ(spreadZeroOnly.rules()[0].weight, 2.0);
    EXPECT_EQ(spreadZeroOnly.rules()[1].weight, 0.0);  // a spread-0 rule is feasible
    EXPECT_EQ(spreadZeroOnly.rules()[2].weight, 0.0);
    EXPECT_EQ(spreadZeroOnly.rules()[3].weight, 0.2);
    EXPECT_EQ(spreadZeroOnly.rules()[1].candidateCount, 4u);  // candidates() still lists them
    ompl::RNG rng(3);
    for (int i = 0; i < 200; ++i)
        EXPECT_EQ(spreadZeroOnly.sample(rng).spread, spread::twoOpposingOne);
    // no feasible spread-0 rule (side too wide for the hand, caps fit): the circle rules keep their weight
    const auto cone = Primitive::create({ShapeType::Cone, {0.1, 0.04}});
    ApproachOptions tiny;
    tiny.maxAperture = 0.001;  // only the apex rule is feasible
    tiny.circlePreshapeWeight = 0.0;
    const ApproachRules apexOnly(cone, tiny);
    EXPECT_FALSE(apexOnly.rules()[0].feasible);
    EXPECT_TRUE(apexOnly.rules()[2].feasible);
    EXPECT_EQ(apexOnly.rules()[2].weight, 0.5);
    EXPECT_FALSE(apexOnly.empty());
    // explicit weights are used as given
    ApproachOptions explicitWeights;
    explicitWeights.ruleWeights = {1.0, 1.0, 1.0, 1.0, 1.0};
    explicitWeights.circlePreshapeWeight = 0.0;
    EXPECT_EQ(ApproachRules(can, explicitWeights).rules()[2].weight, 1.0);
    ApproachOptions bad;
    bad.circlePreshapeWeight = -1.0;
    EXPECT_ERROR_MATCHES(ApproachRules(can, bad), "ApproachOptions.circlePreshapeWeight must be finite and >= 0");
}

TEST(ApproachRulesShapes, ApexWeightKeepsConeTipsOutOfTheFallback)
{
    const auto cone = Primitive::create({ShapeType::Cone, {0.1, 0.04}});
    ApproachOptions miller;
    miller.circlePreshapeWeight = 1.0;  // what GraspGoalRegion's circle fallback samples with
    const ApproachRules fallback(cone, miller);
    ASSERT_EQ(fallback.rules()[2].name, "cone_apex");
    EXPECT_EQ(fallback.rules()[1].weight, 0.5);  // cone_base: circle preshape, restored
    EXPECT_EQ(fallback.rules()[2].weight, 0.0);  // cone_apex: apexWeight 0 while the side is feasible
    miller.apexWeight = 1.0;
    EXPECT_EQ(ApproachRules(cone, miller).rules()[2].weight, 0.5);
    // the apex alone (nothing else fits the hand) keeps its weight
    ApproachOptions tiny;
    tiny.maxAperture = 0.001;
    EXPECT_EQ(ApproachRules(cone, tiny).rules()[2].weight, 0.5);
    const auto frustumApex = Primitive::create({ShapeType::TruncatedCone, {0.1, 0.04, 0.0}});
    EXPECT_EQ(ApproachRules(frustumApex, miller).rules()[2].weight, 0.5);
    miller.apexWeight = 0.0;
    EXPECT_EQ(ApproachRules(frustumApex, miller).rules()[2].weight, 0.0);
    // a truncated cone's cap on its narrower end counts as its tip, the wider cap does not
    const auto frustum = Primitive::create({ShapeType::TruncatedCone, {0.1, 0.04, 0.02}});
    const ApproachRules narrowTop(frustum, miller);
    EXPECT_EQ(narrowTop.rules()[1].weight, 0.5);  // bottom cap (r 0.04)
    EXPECT_EQ(narrowTop.rules()[2].weight, 0.0);  // top cap (r 0.02)
    const ApproachRules narrowBottom(Primitive::create({ShapeType::TruncatedCone, {0.1, 0.02, 0.04}}), miller);
    EXPECT_EQ(narrowBottom.rules()[1].weight, 0.0);
    EXPECT_EQ(narrowBottom.rules()[2].weight, 0.5);
    miller.apexWeight = 1.0;
    EXPECT_EQ(ApproachRules(frustum, miller).rules()[2].weight, 0.5);
    ApproachOptions bad;
    bad.apexWeight = -1.0;
    EXPECT_ERROR_MATCHES(ApproachRules(cone, bad), "ApproachOptions.apexWeight");
}

// ---------------------------------------------------------------------------------------- object sizes

namespace
{
    /** The objects of the size sweep (bench/size_sweep.cpp) at width \a s (m): sphere r s/2; ellipsoid (0.7 s, s/2,
        s/2); box s x 1.5 s x 0.12; cylinder r s/2 h 0.12; capsule r s/2, cylindrical part 0.06; cone r s/2 h 0.12;
        truncated cone r s/2 and 0.55 s/2, h 0.12. */
    PrimitivePtr sweepObject(const std::string &category, double s)
    {
        const double r = 0.5 * s;
        if (category == "sphere")
            return makePrimitive(ShapeType::Sphere, {r});
        if (category == "ellipsoid")
            return makePrimitive(ShapeType::Ellipsoid, {1.4 * r, r, r});
        if (category == "box")
            return makePrimitive(ShapeType::Box, {s, 1.5 * s, 0.12});
        if (category == "cylinder")
            return makePrimitive(ShapeType::Cylinder, {0.12, r});
        if (category == "capsule")
            return makePrimitive(ShapeType::Capsule, {0.06, r});
        if (category == "cone")
            return makePrimitive(ShapeType::Cone, {0.12, r});
        return makePrimitive(ShapeType::TruncatedCone, {0.12, r, 0.55 * r});
    }

    /** The documented size ranges (object width, m; docs/ROBOT.md, "Object sizes"). */
    struct SizeRange
    {
        const char *category;
        double min, max;
    };
    const SizeRange kDocumentedSizes[] = {{"sphere", 0.055, 0.075},  {"ellipsoid", 0.055, 0.075},
                                          {"box", 0.02, 0.075},      {"cylinder", 0.045, 0.075},
                                          {"capsule", 0.02, 0.075},  {"cone", 0.04, 0.075},
                                          {"truncated_cone", 0.045, 0.085}};

    constexpr double kPalmRadius = 0.0445;  // the bundled palm cylinder

    /* Smallest gap (m) between the object and the open spread-0 fingers (inner faces at x = +-aperture/2 of G, over
       the F1/F2 pair's band |y| <= pairHalfWidth) when the hand slides from candidate \a c along G z until its palm
       touches the object (points: the object's surface, in O), over \a depth (m) past the palm. */
    double fingerGap(const ApproachCandidate &c, const HandGeometry &hand, const std::vector<Eigen::Vector3d> &points,
                     double depth)
    {
        const Eigen::Isometry3d X_GO = c.X_OG.inverse();
        double palmContact = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d &q : points)
        {
            const Eigen::Vector3d g = X_GO * q;
            if (std::hypot(g.x(), g.y()) <= kPalmRadius)
                palmContact = std::min(palmContact, g.z());
        }
        const double reach = palmContact + depth;
        double gap = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d &q : points)
        {
            const Eigen::Vector3d g = X_GO * q;
            if (g.z() <= reach && std::abs(g.y()) <= hand.pairHalfWidth)
                gap = std::min(gap, 0.5 * hand.aperture - std::abs(g.x()));
        }
        return gap;
    }
}  // namespace

TEST(ApproachRulesSizes, HandGeometryDefaultsAreTheBundledHand)
{
    // the defaults are what BarrettHand measures on the bundled model: pads 9.5 mm inside knuckles 0.05 m either side
    // of the palm axis, 0.12 m straight fingers from 5 mm behind the palm surface, G 0.04 m past the palm
    auto model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf());
    SceneObject far;
    far.id = "far";
    ScenePrimitive p;
    p.shape = {ShapeType::Sphere, {0.03}};
    p.X_WS.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
    far.primitives.push_back(p);
    auto scene = std::make_shared<CollisionScene>(model, std::vector<SceneObject>{far});
    const HandGeometry measured = BarrettHand(scene, 0).openGeometry(), d;
    EXPECT_NEAR(measured.aperture, 2.0 * (0.05 - 0.0095), 1e-9);
    EXPECT_NEAR(measured.fingertipReach, 0.075, 1e-9);
    EXPECT_NEAR(measured.fingerLength, 0.115, 1e-9);
    EXPECT_NEAR(measured.pairHalfWidth, 0.025 + 0.0105, 1e-9);
    EXPECT_NEAR(measured.aperture, d.aperture, 1e-9);
    EXPECT_NEAR(measured.fingertipReach, d.fingertipReach, 1e-9);
    EXPECT_NEAR(measured.fingerLength, d.fingerLength, 1e-9);
    EXPECT_NEAR(measured.pairHalfWidth, d.pairHalfWidth, 1e-9);
    EXPECT_NEAR(measured.circleAperture, d.circleAperture, 1e-4);
    // the circle preshape surrounds more than the spread-0 fingers straddle, less than its knuckle circle
    EXPECT_GT(measured.circleAperture, measured.aperture);
    EXPECT_LT(measured.circleAperture, 2.0 * 0.0686);
    // F1's closing plane (flexion axis (sin 60, cos 60) through its knuckle (-0.025, 0.0683)) passes 28.6 mm from
    // the knuckle circle's centre (-0.0186, 0); F3's passes through it
    EXPECT_NEAR(measured.circleMinWidth, 0.0572, 2e-4);
    EXPECT_NEAR(measured.circleMinWidth, d.circleMinWidth, 2e-4);
    EXPECT_NO_THROW(measured.validate());
}

TEST(ApproachRulesSizes, StandoffAndApertureFollowTheHand)
{
    const HandGeometry bh;
    // the stand-off puts the open fingertips standoffClearance before the surface
    const ApproachRules can(makePrimitive(ShapeType::Cylinder, {0.12, 0.03}));
    EXPECT_NEAR(can.options().standoff, bh.fingertipReach + can.options().standoffClearance, 1e-12);
    ASSERT_TRUE(can.options().hand.has_value());
    for (const ApproachCandidate &c : can.candidates())
        EXPECT_NEAR(can.primitive()->signedDistance(c.X_OG.translation()), can.options().standoff, 1e-9);
    // side and cap pinch up to the fingers' aperture, circle-preshape caps up to the circle's
    const double rMax = 0.5 * bh.aperture;
    const ApproachRules widest(makePrimitive(ShapeType::Cylinder, {0.12, rMax - 1e-6}));
    EXPECT_TRUE(widest.rules()[0].feasible);
    EXPECT_TRUE(widest.rules()[4].feasible);
    const ApproachRules tooWide(makePrimitive(ShapeType::Cylinder, {0.12, rMax + 1e-4}));
    EXPECT_FALSE(tooWide.rules()[0].feasible);
    EXPECT_FALSE(tooWide.rules()[4].feasible);
    EXPECT_TRUE(tooWide.rules()[2].feasible);  // top cap, circle preshape
    EXPECT_FALSE(ApproachRules(makePrimitive(ShapeType::Cylinder, {0.12, 0.5 * bh.circleAperture + 1e-4})).rules()[2].feasible);
    // and down to the narrowest width all its fingers' closing planes cut
    EXPECT_TRUE(ApproachRules(makePrimitive(ShapeType::Cylinder, {0.12, 0.5 * bh.circleMinWidth + 1e-4})).rules()[2].feasible);
    EXPECT_FALSE(ApproachRules(makePrimitive(ShapeType::Cylinder, {0.12, 0.5 * bh.circleMinWidth - 1e-4})).rules()[2].feasible);
    EXPECT_FALSE(ApproachRules(makePrimitive(ShapeType::Sphere, {0.5 * bh.circleMinWidth - 1e-4})).rules()[0].feasible);
    EXPECT_TRUE(ApproachRules(makePrimitive(ShapeType::Sphere, {rMax - 1e-6})).rules()[1].feasible);
    EXPECT_FALSE(ApproachRules(makePrimitive(ShapeType::Sphere, {rMax + 1e-4})).rules()[1].feasible);
    EXPECT_FALSE(ApproachRules(makePrimitive(ShapeType::Box, {bh.aperture + 1e-4, 0.2, 0.2})).rules()[0].feasible);

    // a hand that opens wider and has longer fingers: both scale
    ApproachOptions big;
    big.hand = bh;
    big.hand->aperture = 0.16;
    big.hand->circleAperture = 0.2;
    big.hand->fingertipReach = 0.1;
    big.hand->fingerLength = 0.14;
    const ApproachRules jar(makePrimitive(ShapeType::Cylinder, {0.14, 0.07}), big);
    EXPECT_TRUE(jar.rules()[0].feasible);
    EXPECT_NEAR(jar.options().standoff, 0.105, 1e-12);
    for (const ApproachCandidate &c : jar.candidates())
        EXPECT_NEAR(jar.primitive()->signedDistance(c.X_OG.translation()), 0.105, 1e-9);
    EXPECT_FALSE(ApproachRules(makePrimitive(ShapeType::Cylinder, {0.14, 0.07})).rules()[0].feasible);
    // explicit values win
    big.standoff = 0.08;
    big.maxAperture = 0.1;
    const ApproachRules fixed(makePrimitive(ShapeType::Cylinder, {0.14, 0.07}), big);
    EXPECT_EQ(fixed.options().standoff, 0.08);
    EXPECT_FALSE(fixed.rules()[0].feasible);
    EXPECT_TRUE(ApproachRules(makePrimitive(ShapeType::Cylinder, {0.14, 0.05}), big).rules()[0].feasible);
}

TEST(ApproachRulesSizes, EveryDocumentedSizeHasRulesWhoseFingersPassTheObject)
{
    const HandGeometry hand;
    const double fc = ApproachOptions().fingerClearance;
    for (const SizeRange &range : kDocumentedSizes)
        for (int k = 0; k <= 6; ++k)
        {
            const double s = range.min + (range.max - range.min) * k / 6.0;
            const PrimitivePtr p = sweepObject(range.category, s);
            const ApproachRules rules(p);
            ASSERT_FALSE(rules.empty()) << p->describe();
            bool spreadZero = false;
            for (const ApproachRuleInfo &info : rules.rules())
                spreadZero = spreadZero || (info.feasible && info.weight > 0.0 && info.spread == spread::twoOpposingOne);
            EXPECT_TRUE(spreadZero) << p->describe() << ": no feasible two-opposing-one rule";
            // every sampled spread-0 approach lets the open fingers pass the object with the finger clearance when
            // the object is narrow enough for that
            ompl::RNG rng(11 + k), surface(3);
            std::vector<Eigen::Vector3d> points;
            for (int i = 0; i < 4000; ++i)
                points.push_back(p->sampleSurface(surface));
            int checked = 0;
            for (int i = 0; i < 150; ++i)
            {
                const ApproachCandidate c = rules.sample(rng);
                if (c.spread != spread::twoOpposingOne)
                    continue;
                EXPECT_GT(c.width, 0.0);
                EXPECT_LE(c.width, hand.aperture + 1e-12);
                if (c.width > hand.aperture - 2.0 * fc)
                    continue;  // too wide to pass with the clearance: the first finger to touch ends the slide
                ++checked;
                // the whole fingers; a cap pinch closes within about a radius of the cap (a finger meeting the side
                // lower down ends the slide a little earlier)
                const bool pinch = rules.rules()[c.rule].name.find("cap_pinch") != std::string::npos;
                EXPECT_GE(fingerGap(c, hand, points, pinch ? 0.5 * c.width : hand.fingerLength), fc - 5e-4)
                    << p->describe() << " rule " << rules.rules()[c.rule].name << " width " << c.width;
            }
            if (s <= hand.aperture - 2.0 * fc)
            {
                EXPECT_GT(checked, 20) << p->describe();
            }
        }
}

namespace
{
    /** Calls \a f on each of 3000 candidates drawn from \a rules (RNG seed \a seed) that rule 0 produced; returns
        how many there were. */
    template <typename F>
    int forEachRule0Sample(const ApproachRules &rules, std::uint_fast32_t seed, F f)
    {
        ompl::RNG rng(seed);
        int n = 0;
        for (int i = 0; i < 3000; ++i)
        {
            const ApproachCandidate c = rules.sample(rng);
            if (c.rule != 0)
                continue;
            ++n;
            f(c);
        }
        return n;
    }
}  // namespace

TEST(ApproachRulesSizes, JitterShrinksWithTheClearance)
{
    const HandGeometry hand;
    const double fc = ApproachOptions().fingerClearance;
    // a thin can keeps the full jitter, one as wide as the aperture less the clearance is approached exactly
    auto sideSamples = [](double r, double &maxTilt, double &maxRoll) {
        const auto can = std::make_shared<CylinderPrimitive>(0.12, r);
        maxTilt = maxRoll = 0.0;
        return forEachRule0Sample(ApproachRules(can), 5, [&](const ApproachCandidate &c) {
            const Eigen::Vector3d z = c.X_OG.linear().col(2);
            const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * z;
            maxTilt = std::max(maxTilt, angleBetween(z, -can->outwardNormal(target)));
            maxRoll = std::max(maxRoll, std::acos(std::min(1.0, std::abs(c.X_OG.linear().col(1).z()))));
        });
    };
    const ApproachOptions o;
    double tilt = 0.0, roll = 0.0;
    EXPECT_GT(sideSamples(0.02, tilt, roll), 1000);
    EXPECT_GT(tilt, 0.9 * o.maxTilt);
    EXPECT_GT(roll, 0.8 * o.maxRoll);
    EXPECT_GT(sideSamples(0.5 * hand.aperture - fc, tilt, roll), 1000);
    EXPECT_LT(tilt, 1e-9);
    EXPECT_LT(roll, 1e-6);
    // in between: some tilt, bounded by half of the clearance (the side shares it with the roll) over the radius
    const double r = 0.03, b = (0.5 * hand.aperture - r - fc) / 2.0;
    sideSamples(r, tilt, roll);
    EXPECT_GT(tilt, 0.0);
    EXPECT_LE(tilt, std::atan2(b, r) + 1e-9);
    // a box face as wide as the aperture less the clearance: the target stays on the face's centre line
    const double w = hand.aperture - 2.0 * fc;
    const ApproachRules box(makePrimitive(ShapeType::Box, {w, 0.1, 0.12}));
    ompl::RNG rng(7);
    for (int i = 0; i < 300; ++i)
    {
        const ApproachCandidate c = box.sample(rng);
        if (c.rule != 0)
            continue;
        const Eigen::Vector3d target = c.X_OG.translation() + c.standoff * c.X_OG.linear().col(2);
        EXPECT_NEAR(target.x(), 0.0, 1e-9) << "no offset across the 'w' side";
    }
    // wider, leaving 1-3 mm per side: approached exactly too (the full jitter landed a finger on it)
    EXPECT_GT(sideSamples(0.5 * hand.aperture - 0.002, tilt, roll), 1000);
    EXPECT_LT(tilt, 1e-9);
    EXPECT_LT(roll, 1e-6);
    // within 1 mm of the aperture the straddling fingers would graze it: the full jitter again
    EXPECT_GT(sideSamples(0.5 * hand.aperture - 1e-4, tilt, roll), 1000);
    EXPECT_GT(tilt, 0.9 * o.maxTilt);
}

TEST(ApproachRulesJitter, MaxClosingTurnKeepsTheClosingDirectionSquareToTheObject)
{
    // a can's side (G y along the axis) and a box's faces: with no closing turn G x stays normal to the axis / to
    // the face pair, while the tilt about G x keeps its range; a limit bounds the turn of G x
    auto turns = [](const PrimitivePtr &p, double limit, double &maxTurn, double &maxTilt) {
        ApproachOptions o;
        o.maxClosingTurn = limit;
        maxTurn = maxTilt = 0.0;
        return forEachRule0Sample(ApproachRules(p, o), 11, [&](const ApproachCandidate &c) {
            const Eigen::Vector3d x = c.X_OG.linear().col(0), z = c.X_OG.linear().col(2);
            // the can's axis is O z; the box's closing directions (a face's shorter side) are O's axes
            const double turn = p->type() == ShapeType::Cylinder ? std::asin(std::min(1.0, std::abs(x.z())))
                                                                  : std::acos(std::min(1.0, x.cwiseAbs().maxCoeff()));
            maxTurn = std::max(maxTurn, turn);
            maxTilt = std::max(maxTilt, std::asin(std::min(1.0, std::abs(z.z()))));  // the can: along its axis
        });
    };
    const ApproachOptions defaults;
    double turn = 0.0, tilt = 0.0;
    const auto can = std::make_shared<CylinderPrimitive>(0.12, 0.02);
    EXPECT_GT(turns(can, std::numeric_limits<double>::infinity(), turn, tilt), 1000);
    EXPECT_GT(turn, 0.5 * defaults.maxRoll);
    EXPECT_GT(turns(can, 0.0, turn, tilt), 1000);
    EXPECT_LT(turn, 1e-9);
    EXPECT_GT(tilt, 0.8 * defaults.maxTilt);  // the approach still tilts along the axis
    EXPECT_GT(turns(can, 0.1, turn, tilt), 1000);
    EXPECT_GT(turn, 0.05);
    EXPECT_LE(turn, 0.1 + 1e-9);
    const PrimitivePtr box = makePrimitive(ShapeType::Box, {0.04, 0.06, 0.12});
    EXPECT_GT(turns(box, 0.0, turn, tilt), 300);
    EXPECT_LT(turn, 1e-9);
}
