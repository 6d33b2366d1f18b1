#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <fcl/geometry/collision_geometry.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/Primitive.h"
#include "../polyhedra.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    constexpr double kPi = 3.14159265358979323846;

    struct PrimitiveCase
    {
        std::string name;
        ShapeType type;
        std::vector<double> dimensions;
        std::vector<Eigen::Vector3d> vertices;  ///< convex polyhedra
    };

    std::ostream &operator<<(std::ostream &os, const PrimitiveCase &c)
    {
        return os << c.name;
    }

    const std::vector<PrimitiveCase> &primitiveCases()
    {
        static const std::vector<PrimitiveCase> cases = {
            {"sphere", ShapeType::Sphere, {0.05}, {}},
            {"ellipsoid", ShapeType::Ellipsoid, {0.06, 0.04, 0.03}, {}},
            {"ellipsoid_oblate", ShapeType::Ellipsoid, {0.05, 0.05, 0.02}, {}},
            {"ellipsoid_prolate_y", ShapeType::Ellipsoid, {0.03, 0.08, 0.03}, {}},
            {"box", ShapeType::Box, {0.07, 0.05, 0.12}, {}},
            {"cube", ShapeType::Box, {0.07, 0.07, 0.07}, {}},
            {"cylinder_can", ShapeType::Cylinder, {0.12, 0.03}, {}},
            {"cylinder_disc", ShapeType::Cylinder, {0.01, 0.05}, {}},
            {"capsule", ShapeType::Capsule, {0.1, 0.03}, {}},
            {"cone", ShapeType::Cone, {0.1, 0.04}, {}},
            {"truncated_cone", ShapeType::TruncatedCone, {0.1, 0.04, 0.02}, {}},
            {"truncated_cone_inverted", ShapeType::TruncatedCone, {0.08, 0.02, 0.05}, {}},
            {"truncated_cone_apex", ShapeType::TruncatedCone, {0.1, 0.04, 0.0}, {}},
            {"polyhedron_box", ShapeType::ConvexPolyhedron, {}, ompl_grasp_test::boxCorners(0.07, 0.05, 0.12)},
            {"polyhedron_hex_prism", ShapeType::ConvexPolyhedron, {}, ompl_grasp_test::prismVertices(6, 0.035, 0.12)},
            {"polyhedron_wedge", ShapeType::ConvexPolyhedron, {}, ompl_grasp_test::wedgeVertices(0.06, 0.1, 0.1)},
            {"polyhedron_pyramid_frustum", ShapeType::ConvexPolyhedron, {},
             ompl_grasp_test::frustumVertices(0.07, 0.04, 0.1)},
            {"polyhedron_random_hull", ShapeType::ConvexPolyhedron, {}, ompl_grasp_test::randomHullPoints(40, 0.05, 3)},
        };
        return cases;
    }

    PrimitivePtr makePrimitive(const PrimitiveCase &c)
    {
        ShapeSpec spec;
        spec.type = c.type;
        spec.dimensions = c.dimensions;
        spec.vertices = c.vertices;
        return Primitive::create(spec);
    }

    std::vector<Eigen::Vector3d> surfaceSamples(const Primitive &p, int n, std::uint_fast32_t seed,
                                                std::vector<Eigen::Vector3d> *normals = nullptr)
    {
        ompl::RNG rng(seed);
        std::vector<Eigen::Vector3d> points(n);
        if (normals)
            normals->resize(n);
        for (int i = 0; i < n; ++i)
            points[i] = p.sampleSurface(rng, normals ? &(*normals)[i] : nullptr);
        return points;
    }

    Eigen::Vector3d numericGradient(const Primitive &p, const Eigen::Vector3d &x, double step)
    {
        Eigen::Vector3d g;
        for (int i = 0; i < 3; ++i)
        {
            Eigen::Vector3d a = x, b = x;
            a[i] += step;
            b[i] -= step;
            g[i] = (p.signedDistance(a) - p.signedDistance(b)) / (2.0 * step);
        }
        return g;
    }

    /* Query points: random in a cube around the shape plus hand-picked special points. */
    std::vector<Eigen::Vector3d> queryPoints(const Primitive &p, int random, std::uint_fast32_t seed)
    {
        const double R = p.boundingRadius();
        ompl::RNG rng(seed);
        std::vector<Eigen::Vector3d> q;
        for (int i = 0; i < random; ++i)
            q.emplace_back(rng.uniformReal(-1.5 * R, 1.5 * R), rng.uniformReal(-1.5 * R, 1.5 * R),
                           rng.uniformReal(-1.5 * R, 1.5 * R));
        // near-surface points on both sides
        for (int i = 0; i < random / 4; ++i)
        {
            Eigen::Vector3d n;
            const Eigen::Vector3d s = p.sampleSurface(rng, &n);
            q.push_back(s + rng.uniformReal(-0.2 * R, 0.2 * R) * n);
        }
        q.push_back(Eigen::Vector3d::Zero());
        q.push_back(p.centerOfMass());
        for (double z : {-1.4, -0.9, -0.5, -0.2, 0.0, 0.3, 0.7, 0.95, 1.3})
            q.emplace_back(0.0, 0.0, z * R);  // on the axis, including beyond caps and apex
        for (double z : {-1.2, 0.0, 1.2})
            q.emplace_back(1.3 * R, 0.0, z * R);
        q.emplace_back(0.3 * R, 0.2 * R, 1e-200);  // next to the z = 0 plane (ellipsoid special case)
        q.emplace_back(0.3 * R, 1e-200, 0.1 * R);
        return q;
    }

    class PrimitiveTest : public ::testing::TestWithParam<PrimitiveCase>
    {
    };

    TEST_P(PrimitiveTest, BasicProperties)
    {
        const auto p = makePrimitive(GetParam());
        EXPECT_EQ(p->type(), GetParam().type);
        EXPECT_EQ(p->spec().dimensions, GetParam().dimensions);
        ASSERT_TRUE(p->collisionGeometry() != nullptr);
        const fcl::NODE_TYPE expected[] = {fcl::GEOM_BOX,       fcl::GEOM_SPHERE,  fcl::GEOM_CYLINDER, fcl::GEOM_CONE,
                                           fcl::GEOM_ELLIPSOID, fcl::GEOM_CAPSULE, fcl::GEOM_CONVEX, fcl::GEOM_CONVEX};
        EXPECT_EQ(p->collisionGeometry()->getNodeType(), expected[static_cast<int>(p->type())]);
        EXPECT_EQ(p->describe().rfind(shapeTypeName(p->type()), 0), 0u) << p->describe();
        EXPECT_GT(p->volume(), 0.0);
        EXPECT_GT(p->surfaceArea(), 0.0);
        EXPECT_GT(p->characteristicLength(), 0.0);
        EXPECT_NEAR(p->boundingRadius(), boundingRadius(p->spec()), 1e-15);
    }

    TEST_P(PrimitiveTest, SamplesLieOnSurfaceWithUnitNormals)
    {
        const auto p = makePrimitive(GetParam());
        std::vector<Eigen::Vector3d> normals;
        const auto points = surfaceSamples(*p, 5000, 7, &normals);
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            ASSERT_LT(std::abs(p->signedDistance(points[i])), 1e-9) << points[i].transpose();
            ASSERT_NEAR(normals[i].norm(), 1.0, 1e-12);
            EXPECT_LT((p->outwardNormal(points[i]) - normals[i]).norm(), 1e-9) << points[i].transpose();
            EXPECT_LT((p->closestSurfacePoint(points[i]) - points[i]).norm(), 1e-9) << points[i].transpose();
        }
    }

    TEST_P(PrimitiveTest, NormalsPointOutwardAndMatchGradient)
    {
        const auto p = makePrimitive(GetParam());
        std::vector<Eigen::Vector3d> normals;
        const auto points = surfaceSamples(*p, 1000, 11, &normals);
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            const Eigen::Vector3d &x = points[i], &n = normals[i];
            EXPECT_LT(p->signedDistance(x - 1e-6 * n), 0.0);
            EXPECT_GT(p->signedDistance(x + 1e-6 * n), 0.0);
            // outside a convex body the distance is C^1 and its gradient is the normal of the closest point (a
            // polyhedron's small faces put samples within a micrometre of an edge: a finer step there)
            const double step = p->type() == ShapeType::ConvexPolyhedron ? 1e-9 : 1e-6;
            const Eigen::Vector3d g = numericGradient(*p, x + 1e-3 * n, step);
            EXPECT_LT((g - n).norm(), 1e-5) << "at " << x.transpose() << " n " << n.transpose();
        }
    }

    TEST_P(PrimitiveTest, ClosestPointMatchesBruteForce)
    {
        const auto p = makePrimitive(GetParam());
        const int n = 60000;
        const auto dense = surfaceSamples(*p, n, 3);
        const double spacing = std::sqrt(p->surfaceArea() / n);
        for (const Eigen::Vector3d &x : queryPoints(*p, 240, 5))
        {
            Eigen::Vector3d normal;
            const Eigen::Vector3d q = p->closestSurfacePoint(x, &normal);
            const double d = (x - q).norm();
            const double sd = p->signedDistance(x);
            ASSERT_LT(std::abs(p->signedDistance(q)), 1e-9) << "query " << x.transpose();
            EXPECT_NEAR(std::abs(sd), d, 1e-9) << "query " << x.transpose();
            EXPECT_NEAR(normal.norm(), 1.0, 1e-12);
            double best = std::numeric_limits<double>::infinity();
            for (const auto &s : dense)
                best = std::min(best, (s - x).squaredNorm());
            best = std::sqrt(best);
            EXPECT_GE(best, d - 1e-9) << "a surface sample is closer than the closest point, query " << x.transpose();
            EXPECT_LE(best, d + 8.0 * spacing) << "query " << x.transpose();
            if (d > 1e-9)
            {
                const Eigen::Vector3d dir = (sd > 0.0 ? Eigen::Vector3d(x - q) : Eigen::Vector3d(q - x)) / d;
                EXPECT_LT((dir - normal).norm(), 1e-6) << "query " << x.transpose() << " sd " << sd;
            }
        }
    }

    /* Regions with known area share, per shape, to test area-uniform sampling. */
    struct Region
    {
        std::string name;
        std::function<bool(const Eigen::Vector3d &, const Eigen::Vector3d &)> contains;
        double fraction;
    };

    /* Ellipsoid area (total and of the part x > a/2) by midpoint quadrature of |r_theta x r_phi|. */
    void ellipsoidAreas(double a, double b, double c, double &total, double &capX)
    {
        const int nt = 2000, np = 2000;
        total = capX = 0.0;
        for (int i = 0; i < nt; ++i)
        {
            const double t = kPi * (i + 0.5) / nt;
            for (int j = 0; j < np; ++j)
            {
                const double f = 2.0 * kPi * (j + 0.5) / np;
                const Eigen::Vector3d rt(a * std::cos(t) * std::cos(f), b * std::cos(t) * std::sin(f),
                                         -c * std::sin(t));
                const Eigen::Vector3d rf(-a * std::sin(t) * std::sin(f), b * std::sin(t) * std::cos(f), 0.0);
                const double dA = rt.cross(rf).norm() * (kPi / nt) * (2.0 * kPi / np);
                total += dA;
                if (std::sin(t) * std::cos(f) > 0.5)
                    capX += dA;
            }
        }
    }

    std::vector<Region> regionsFor(const Primitive &p)
    {
        const auto &d = p.spec().dimensions;
        const double A = p.surfaceArea();
        std::vector<Region> regions;
        switch (p.type())
        {
            case ShapeType::Sphere:
                regions.push_back({"z>r/2", [r = d[0]](const auto &x, const auto &) { return x.z() > 0.5 * r; }, 0.25});
                regions.push_back({"x>0", [](const auto &x, const auto &) { return x.x() > 0.0; }, 0.5});
                break;
            case ShapeType::Box:
                for (int axis = 0; axis < 3; ++axis)
                    for (double s : {-1.0, 1.0})
                    {
                        const double area = d[(axis + 1) % 3] * d[(axis + 2) % 3];
                        regions.push_back({"face" + std::to_string(axis) + (s > 0 ? "+" : "-"),
                                           [axis, s](const auto &, const auto &n) { return n[axis] * s > 0.5; },
                                           area / A});
                    }
                break;
            case ShapeType::Capsule:
            {
                const double l = d[0], r = d[1];
                regions.push_back({"side", [l](const auto &x, const auto &) { return std::abs(x.z()) < 0.5 * l; },
                                   2.0 * kPi * r * l / A});
                regions.push_back(
                    {"top_end", [l](const auto &x, const auto &) { return x.z() > 0.5 * l; }, 2.0 * kPi * r * r / A});
                break;
            }
            case ShapeType::Cylinder:
            case ShapeType::Cone:
            case ShapeType::TruncatedCone:
            {
                const double h = d[0], rb = d[1];
                const double rt = p.type() == ShapeType::Cylinder ? d[1] : (p.type() == ShapeType::Cone ? 0.0 : d[2]);
                const double slant = std::hypot(h, rb - rt);
                regions.push_back(
                    {"bottom", [](const auto &, const auto &n) { return n.z() < -1.0 + 1e-12; }, kPi * rb * rb / A});
                regions.push_back(
                    {"top", [](const auto &, const auto &n) { return n.z() > 1.0 - 1e-12; }, kPi * rt * rt / A});
                const double rm = 0.5 * (rb + rt);
                regions.push_back({"side_upper_half",
                                   [](const auto &x, const auto &n)
                                   { return std::abs(n.z()) < 1.0 - 1e-12 && x.z() > 0; },
                                   kPi * (rm + rt) * 0.5 * slant / A});
                break;
            }
            case ShapeType::ConvexPolyhedron:
            {
                // each of the largest faces (up to 4) by its normal
                const auto &poly = static_cast<const ConvexPolyhedronPrimitive &>(p);
                double sum = 0.0;
                for (const auto &f : poly.faces())
                    sum += f.area;
                EXPECT_NEAR(sum, A, 1e-12 * A);
                for (std::size_t i = 0; i < std::min<std::size_t>(4, poly.faces().size()); ++i)
                {
                    const Eigen::Vector3d m = poly.faces()[i].normal;
                    regions.push_back({"face" + std::to_string(i),
                                       [m](const auto &, const auto &n) { return n.dot(m) > 1.0 - 1e-9; },
                                       poly.faces()[i].area / A});
                }
                break;
            }
            case ShapeType::Ellipsoid:
            {
                double total, cap;
                ellipsoidAreas(d[0], d[1], d[2], total, cap);
                EXPECT_NEAR(total, A, 1e-5 * A) << "closed-form ellipsoid area vs quadrature";
                regions.push_back(
                    {"x>a/2", [a = d[0]](const auto &x, const auto &) { return x.x() > 0.5 * a; }, cap / total});
                regions.push_back({"z>0", [](const auto &x, const auto &) { return x.z() > 0.0; }, 0.5});
                break;
            }
        }
        return regions;
    }

    TEST_P(PrimitiveTest, SamplingIsAreaUniform)
    {
        const auto p = makePrimitive(GetParam());
        const int n = 200000;
        std::vector<Eigen::Vector3d> normals;
        const auto points = surfaceSamples(*p, n, 13, &normals);
        for (const Region &r : regionsFor(*p))
        {
            int count = 0;
            for (int i = 0; i < n; ++i)
                count += r.contains(points[i], normals[i]) ? 1 : 0;
            const double f = static_cast<double>(count) / n;
            const double sigma = std::sqrt(std::max(r.fraction * (1.0 - r.fraction), 1e-12) / n);
            EXPECT_NEAR(f, r.fraction, 5.0 * sigma + 1e-12) << "region " << r.name;
        }
    }

    TEST_P(PrimitiveTest, CenterOfMassAndVolumeMatchMonteCarlo)
    {
        const auto p = makePrimitive(GetParam());
        const double R = p->boundingRadius();
        ompl::RNG rng(17);
        const int n = 400000;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sumSq = Eigen::Vector3d::Zero();
        int inside = 0;
        for (int i = 0; i < n; ++i)
        {
            const Eigen::Vector3d x(rng.uniformReal(-R, R), rng.uniformReal(-R, R), rng.uniformReal(-R, R));
            if (p->signedDistance(x) < 0.0)
            {
                ++inside;
                sum += x;
                sumSq += x.cwiseProduct(x);
            }
        }
        ASSERT_GT(inside, 1000);
        const Eigen::Vector3d mean = sum / inside;
        const Eigen::Vector3d var = sumSq / inside - mean.cwiseProduct(mean);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(p->centerOfMass()[i], mean[i], 5.0 * std::sqrt(var[i] / inside) + 1e-12) << "axis " << i;
        const double f = static_cast<double>(inside) / n;
        const double cube = 8.0 * R * R * R;
        EXPECT_NEAR(p->volume(), f * cube, 5.0 * std::sqrt(f * (1.0 - f) / n) * cube);
    }

    TEST_P(PrimitiveTest, CharacteristicLengthBoundsTheSurface)
    {
        const auto p = makePrimitive(GetParam());
        double maxDist = 0.0;
        for (const auto &x : surfaceSamples(*p, 20000, 19))
        {
            const double dist = (x - p->centerOfMass()).norm();
            EXPECT_LE(dist, p->characteristicLength() + 1e-12);
            maxDist = std::max(maxDist, dist);
        }
        EXPECT_GE(maxDist, 0.97 * p->characteristicLength());
    }

    TEST_P(PrimitiveTest, CollisionGeometryAgreesWithSignedDistance)
    {
        // FCL geometry and the exact queries use the same frame conventions (cone apex at +z, capsule length,
        // cylinder height); the frustum's FCL polyhedron is inscribed (radial error <= r (1 - cos(pi / 32))).
        const auto p = makePrimitive(GetParam());
        const double probe = 1e-4;
        const fcl::CollisionObjectd shape(p->collisionGeometry(), fcl::Transform3d::Identity());
        const double slack =
            p->type() == ShapeType::TruncatedCone ? p->boundingRadius() * (1.0 - std::cos(kPi / 32)) + 1e-6 : 1e-6;
        int outside = 0, inside = 0;
        for (const Eigen::Vector3d &x : queryPoints(*p, 300, 31))
        {
            const double sd = p->signedDistance(x);
            fcl::Transform3d X = fcl::Transform3d::Identity();
            X.translation() = x;
            const fcl::CollisionObjectd sphere(std::make_shared<fcl::Sphered>(probe), X);
            if (sd > 2.0 * slack + probe)
            {
                ++outside;
                fcl::DistanceRequestd request;
                request.gjk_solver_type = fcl::GST_INDEP;
                request.distance_tolerance = 1e-9;
                fcl::DistanceResultd result;
                fcl::distance(&sphere, &shape, request, result);
                // FCL's GJK distance for curved shapes is accurate to ~1e-4 relative, for polytopes with many small
                // faces to ~3e-4 (it stops early)
                const double gjk = 1e-6 + (p->type() == ShapeType::ConvexPolyhedron ? 3e-4 : 1e-4) * sd;
                EXPECT_GE(result.min_distance + probe, sd - gjk) << x.transpose();
                EXPECT_LE(result.min_distance + probe, sd + slack + gjk) << x.transpose();
            }
            else if (sd < -probe - 1e-6)
            {
                ++inside;
                fcl::CollisionRequestd request;
                fcl::CollisionResultd result;
                EXPECT_GT(fcl::collide(&sphere, &shape, request, result), 0u) << x.transpose();
            }
        }
        EXPECT_GT(outside, 50);
        EXPECT_GT(inside, 5);
    }

    TEST_P(PrimitiveTest, SamplingIsDeterministic)
    {
        const auto p = makePrimitive(GetParam());
        std::vector<Eigen::Vector3d> na, nb;
        const auto a = surfaceSamples(*p, 200, 99, &na);
        const auto b = surfaceSamples(*p, 200, 99, &nb);
        const auto c = surfaceSamples(*p, 200, 100);
        EXPECT_EQ(a, b);
        EXPECT_EQ(na, nb);
        EXPECT_NE(a, c);
    }

    TEST_P(PrimitiveTest, ConcurrentQueriesAgree)
    {
        const auto p = makePrimitive(GetParam());
        const auto queries = queryPoints(*p, 2000, 23);
        std::vector<Eigen::Vector3d> expected(queries.size());
        for (std::size_t i = 0; i < queries.size(); ++i)
            expected[i] = p->closestSurfacePoint(queries[i]);
        std::vector<std::vector<Eigen::Vector3d>> results(4, std::vector<Eigen::Vector3d>(queries.size()));
        std::vector<std::thread> threads;
        for (int t = 0; t < 4; ++t)
            threads.emplace_back(
                [&, t]
                {
                    for (std::size_t i = 0; i < queries.size(); ++i)
                        results[t][i] = p->closestSurfacePoint(queries[i]);
                });
        for (auto &t : threads)
            t.join();
        for (const auto &r : results)
            EXPECT_EQ(r, expected);
    }

    INSTANTIATE_TEST_SUITE_P(AllShapes, PrimitiveTest, ::testing::ValuesIn(primitiveCases()),
                             [](const ::testing::TestParamInfo<PrimitiveCase> &info) { return info.param.name; });

    // ------------------------------------------------------------------------------- exact special cases

    TEST(PrimitiveExact, CylinderRimAndAxis)
    {
        const CylinderPrimitive c(0.12, 0.03);
        Eigen::Vector3d n;
        // outside, nearest to the top rim: the normal is the direction to the query point
        const Eigen::Vector3d p(0.1, 0.0, 0.1);
        Eigen::Vector3d q = c.closestSurfacePoint(p, &n);
        EXPECT_LT((q - Eigen::Vector3d(0.03, 0.0, 0.06)).norm(), 1e-15);
        EXPECT_LT((n - (p - q).normalized()).norm(), 1e-12);
        EXPECT_NEAR(c.signedDistance(p), std::hypot(0.07, 0.04), 1e-15);
        // on the rim: mean of the cap and side normals
        EXPECT_LT(
            (c.outwardNormal(Eigen::Vector3d(0.0, 0.03, 0.06)) - Eigen::Vector3d(0.0, 1.0, 1.0).normalized()).norm(),
            1e-12);
        // inside on the axis near the top: the top cap is nearest
        q = c.closestSurfacePoint(Eigen::Vector3d(0.0, 0.0, 0.05), &n);
        EXPECT_LT((q - Eigen::Vector3d(0.0, 0.0, 0.06)).norm(), 1e-15);
        EXPECT_LT((n - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
        EXPECT_NEAR(c.signedDistance(Eigen::Vector3d(0.0, 0.0, 0.05)), -0.01, 1e-15);
        // the centre: the side is nearest (r = 0.03 < h/2 = 0.06)
        EXPECT_NEAR(c.signedDistance(Eigen::Vector3d::Zero()), -0.03, 1e-15);
        EXPECT_NEAR(c.volume(), kPi * 0.03 * 0.03 * 0.12, 1e-15);
        EXPECT_NEAR(c.surfaceArea(), 2.0 * kPi * 0.03 * (0.03 + 0.12), 1e-15);
        EXPECT_EQ(c.describe(), "cylinder h=0.12 r=0.03");
    }

    TEST(PrimitiveExact, ConeApexAndCenterOfMass)
    {
        const ConePrimitive c(0.1, 0.04);
        Eigen::Vector3d n;
        const Eigen::Vector3d q = c.closestSurfacePoint(Eigen::Vector3d(0.0, 0.0, 0.2), &n);
        EXPECT_LT((q - Eigen::Vector3d(0.0, 0.0, 0.05)).norm(), 1e-15);
        EXPECT_LT((n - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
        EXPECT_LT((c.outwardNormal(Eigen::Vector3d(0.0, 0.0, 0.05)) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
        EXPECT_NEAR(c.centerOfMass().z(), -0.025, 1e-15);
        EXPECT_NEAR(c.volume(), kPi * 0.04 * 0.04 * 0.1 / 3.0, 1e-15);
        EXPECT_NEAR(c.surfaceArea(), kPi * 0.04 * (0.04 + std::hypot(0.04, 0.1)), 1e-15);
        // the lateral normal (h, r) / slant
        const Eigen::Vector3d side = c.outwardNormal(Eigen::Vector3d(0.02, 0.0, 0.0));
        EXPECT_LT((side - Eigen::Vector3d(0.1, 0.0, 0.04).normalized()).norm(), 1e-12);
        EXPECT_TRUE(c.hasApex());
        EXPECT_EQ(c.describe(), "cone h=0.1 r=0.04");
    }

    TEST(PrimitiveExact, TruncatedConeCenterOfMass)
    {
        const double h = 0.1, R = 0.04, r = 0.02;
        const TruncatedConePrimitive f(h, R, r);
        // centroid above the base: h (R^2 + 2 R r + 3 r^2) / (4 (R^2 + R r + r^2))
        const double above = h * (R * R + 2 * R * r + 3 * r * r) / (4 * (R * R + R * r + r * r));
        EXPECT_NEAR(f.centerOfMass().z(), above - 0.5 * h, 1e-15);
        EXPECT_NEAR(f.volume(), kPi * h * (R * R + R * r + r * r) / 3.0, 1e-15);
        EXPECT_EQ(f.describe(), "truncated_cone h=0.1 rb=0.04 rt=0.02");
        EXPECT_FALSE(f.hasApex());
        EXPECT_TRUE(TruncatedConePrimitive(0.1, 0.04, 0.0).hasApex());
    }

    TEST(PrimitiveExact, BoxEdgesCornersAndFaces)
    {
        const BoxPrimitive b(0.2, 0.1, 0.06);
        EXPECT_LT((b.outwardNormal(Eigen::Vector3d(0.1, 0.05, 0.0)) - Eigen::Vector3d(1, 1, 0).normalized()).norm(),
                  1e-15);
        EXPECT_LT(
            (b.outwardNormal(Eigen::Vector3d(-0.1, 0.05, -0.03)) - Eigen::Vector3d(-1, 1, -1).normalized()).norm(),
            1e-15);
        Eigen::Vector3d n;
        const Eigen::Vector3d p(0.3, 0.2, 0.01);
        const Eigen::Vector3d q = b.closestSurfacePoint(p, &n);
        EXPECT_LT((q - Eigen::Vector3d(0.1, 0.05, 0.01)).norm(), 1e-15);
        EXPECT_LT((n - Eigen::Vector3d(0.2, 0.15, 0.0).normalized()).norm(), 1e-12);
        EXPECT_NEAR(b.signedDistance(p), 0.25, 1e-15);
        // inside: the nearest face is z (half extent 0.03)
        EXPECT_NEAR(b.signedDistance(Eigen::Vector3d(0.0, 0.0, 0.01)), -0.02, 1e-15);
        EXPECT_LT((b.outwardNormal(Eigen::Vector3d(0.0, 0.0, 0.01)) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
        EXPECT_NEAR(b.characteristicLength(), 0.5 * std::sqrt(0.04 + 0.01 + 0.0036), 1e-15);
        EXPECT_EQ(b.describe(), "box x=0.2 y=0.1 z=0.06");
    }

    TEST(PrimitiveExact, CapsuleAndSphere)
    {
        const CapsulePrimitive c(0.1, 0.03);
        EXPECT_NEAR(c.signedDistance(Eigen::Vector3d(0.0, 0.0, 0.2)), 0.2 - 0.05 - 0.03, 1e-15);
        EXPECT_NEAR(c.signedDistance(Eigen::Vector3d(0.01, 0.0, 0.02)), -0.02, 1e-15);
        EXPECT_NEAR(c.surfaceArea(), 2 * kPi * 0.03 * 0.1 + 4 * kPi * 0.03 * 0.03, 1e-15);
        EXPECT_NEAR(c.characteristicLength(), 0.08, 1e-15);
        EXPECT_EQ(c.describe(), "capsule l=0.1 r=0.03");
        const SpherePrimitive s(0.05);
        Eigen::Vector3d n;
        EXPECT_NEAR(s.closestSurfacePoint(Eigen::Vector3d::Zero(), &n).norm(), 0.05, 1e-15);
        EXPECT_NEAR(n.norm(), 1.0, 1e-15);
        EXPECT_NEAR(s.surfaceArea(), 4 * kPi * 0.0025, 1e-15);
        EXPECT_EQ(s.describe(), "sphere r=0.05");
    }

    TEST(PrimitiveExact, EllipsoidAreaClosedForms)
    {
        const double a = 0.05, c = 0.02;
        // sphere
        EXPECT_NEAR(EllipsoidPrimitive(a, a, a).surfaceArea(), 4 * kPi * a * a, 1e-14);
        // oblate spheroid a = b > c: 2 pi a^2 (1 + (1 - e^2) / e atanh(e))
        const double eo = std::sqrt(1 - c * c / (a * a));
        EXPECT_NEAR(EllipsoidPrimitive(a, a, c).surfaceArea(),
                    2 * kPi * a * a * (1 + (1 - eo * eo) / eo * std::atanh(eo)), 1e-14);
        // prolate spheroid a > b = c: 2 pi c^2 (1 + a / (c e) asin(e)), e = sqrt(1 - c^2 / a^2)
        EXPECT_NEAR(EllipsoidPrimitive(c, a, c).surfaceArea(), 2 * kPi * c * c * (1 + a / (c * eo) * std::asin(eo)),
                    1e-14);
        // nearly a sphere (c = a (1 - eps)): S = 4 pi a^2 (1 - 2 eps / 3 + O(eps^2)), no cancellation
        EXPECT_NEAR(EllipsoidPrimitive(a, a, a * (1 - 1e-9)).surfaceArea(), 4 * kPi * a * a * (1 - 2e-9 / 3), 1e-17);
    }

    TEST(PrimitiveExact, EllipsoidInteriorAndPlanarQueries)
    {
        const EllipsoidPrimitive e(0.06, 0.04, 0.03);
        Eigen::Vector3d n;
        // the centre: the end of the shortest axis
        const Eigen::Vector3d q = e.closestSurfacePoint(Eigen::Vector3d::Zero(), &n);
        EXPECT_NEAR(std::abs(q.z()), 0.03, 1e-15);
        EXPECT_NEAR(e.signedDistance(Eigen::Vector3d::Zero()), -0.03, 1e-15);
        // an interior point next to the z = 0 plane must give (nearly) the same answer as one on it
        const Eigen::Vector3d on(0.01, 0.005, 0.0), near(0.01, 0.005, 1e-200);
        const Eigen::Vector3d qOn = e.closestSurfacePoint(on), qNear = e.closestSurfacePoint(near);
        EXPECT_GT(qOn.z(), 0.0);
        EXPECT_LT((qOn - qNear).norm(), 1e-14);
        EXPECT_NEAR(e.signedDistance(near), e.signedDistance(on), 1e-14);
        // far away: distance ~ |p| - a
        EXPECT_NEAR(e.signedDistance(Eigen::Vector3d(100.0, 0.0, 0.0)), 100.0 - 0.06, 1e-12);
        EXPECT_EQ(e.describe(), "ellipsoid a=0.06 b=0.04 c=0.03");
    }

    TEST(PrimitiveExact, EllipsoidClosestPointSatisfiesLagrangeConditions)
    {
        // moderate and extreme aspect ratios; queries inside, outside and within 1e-9 of the surface
        const std::vector<Eigen::Vector3d> axes = {
            {0.06, 0.04, 0.03}, {0.1, 0.001, 0.01}, {1.0, 0.01, 0.0005}, {0.05, 0.05, 0.05}, {0.02, 0.2, 0.02}};
        ompl::RNG rng(29);
        for (const auto &e : axes)
        {
            const EllipsoidPrimitive ell(e.x(), e.y(), e.z());
            for (int i = 0; i < 3000; ++i)
            {
                Eigen::Vector3d p;
                if (i % 3 == 0)
                {
                    Eigen::Vector3d n;
                    p = ell.sampleSurface(rng, &n) + rng.uniformReal(-1e-9, 1e-9) * n;
                }
                else
                    p = 1.5 * e.cwiseProduct(Eigen::Vector3d(rng.uniformReal(-1, 1), rng.uniformReal(-1, 1),
                                                             rng.uniformReal(-1, 1)));
                Eigen::Vector3d n;
                const Eigen::Vector3d q = ell.closestSurfacePoint(p, &n);
                EXPECT_NEAR(q.cwiseQuotient(e).squaredNorm(), 1.0, 1e-13) << p.transpose();
                const double d = (p - q).norm();
                // stationarity: p - q is parallel to the normal at q
                EXPECT_LE((p - q).cross(n).norm(), 1e-12 * e.maxCoeff()) << p.transpose();
                // the distance is not larger than to any nearby surface point (a local minimum, checked on a
                // ring of projected neighbours)
                for (int k = 0; k < 8; ++k)
                {
                    const Eigen::Vector3d t = n.unitOrthogonal();
                    const Eigen::Vector3d dir = Eigen::AngleAxisd(k * kPi / 4, n) * t;
                    const Eigen::Vector3d moved = q + 1e-4 * e.minCoeff() * dir;
                    const Eigen::Vector3d onSurface = moved.cwiseQuotient(e).normalized().cwiseProduct(e);
                    EXPECT_GE((p - onSurface).norm(), d - 1e-15) << p.transpose();
                }
            }
        }
    }

    // ------------------------------------------------------------------------------------ bad input

    TEST(PrimitiveErrors, BadSpecsThrow)
    {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const double inf = std::numeric_limits<double>::infinity();
        struct Bad
        {
            ShapeType type;
            std::vector<double> dims;
            const char *pattern;
        };
        const std::vector<Bad> bad = {
            {ShapeType::Sphere, {}, "sphere expects 1 dimensions, got 0"},
            {ShapeType::Sphere, {-0.1}, "sphere dimension \\[0\\] must be a finite value > 0"},
            {ShapeType::Sphere, {0.0}, "sphere dimension \\[0\\].*got 0"},
            {ShapeType::Box, {0.1, 0.2}, "box expects 3 dimensions, got 2"},
            {ShapeType::Box, {0.1, nan, 0.1}, "box dimension \\[1\\]"},
            {ShapeType::Cylinder, {inf, 0.03}, "cylinder dimension \\[0\\]"},
            {ShapeType::Cone, {0.1, 0.0}, "cone dimension \\[1\\]"},
            {ShapeType::Ellipsoid, {0.1, 0.1, -1.0}, "ellipsoid dimension \\[2\\]"},
            {ShapeType::Capsule, {0.1}, "capsule expects 2 dimensions"},
            {ShapeType::TruncatedCone, {0.1, 0.0, 0.02}, "truncated_cone dimension \\[1\\]"},
            {ShapeType::TruncatedCone, {0.1, 0.02, -0.01}, "truncated_cone dimension \\[2\\]"},
        };
        for (const auto &b : bad)
        {
            ShapeSpec spec;
            spec.type = b.type;
            spec.dimensions = b.dims;
            EXPECT_ERROR_MATCHES(Primitive::create(spec), std::string("Primitive::create: ") + b.pattern);
        }
        ShapeSpec unknown;
        unknown.type = static_cast<ShapeType>(42);
        unknown.dimensions = {1.0};
        EXPECT_THROW(Primitive::create(unknown), Error);
    }

    TEST(PrimitiveErrors, BadConstructorArgumentsThrow)
    {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        EXPECT_ERROR_MATCHES(SpherePrimitive(-1.0), "SpherePrimitive: sphere dimension \\[0\\]");
        EXPECT_ERROR_MATCHES(EllipsoidPrimitive(0.1, 0.0, 0.1), "EllipsoidPrimitive: ellipsoid dimension \\[1\\]");
        EXPECT_ERROR_MATCHES(BoxPrimitive(0.1, 0.1, -0.1), "BoxPrimitive: box dimension \\[2\\]");
        EXPECT_ERROR_MATCHES(CapsulePrimitive(nan, 0.1), "CapsulePrimitive: capsule dimension \\[0\\]");
        EXPECT_ERROR_MATCHES(CylinderPrimitive(0.0, 0.1), "CylinderPrimitive: cylinder dimension \\[0\\]");
        EXPECT_ERROR_MATCHES(ConePrimitive(0.1, nan), "ConePrimitive: cone dimension \\[1\\]");
        EXPECT_ERROR_MATCHES(TruncatedConePrimitive(0.1, 0.02, nan),
                             "TruncatedConePrimitive: truncated_cone dimension \\[2\\]");
        EXPECT_NO_THROW(TruncatedConePrimitive(0.1, 0.02, 0.0));
    }
}  // namespace

TEST(Primitive, DistanceLowerBoundNeverExceedsTheSignedDistance)
{
    // the sphere, box and capsule return signedDistance() itself; the ellipsoid's separating-plane bound and the
    // edge-line bound of the frustums (cylinder, cone) are below it outside, <= 0 inside, tight where a face is nearest
    ompl::RNG rng(31);
    for (const PrimitiveCase &c : primitiveCases())
    {
        const PrimitivePtr p = makePrimitive(c);
        const double r = p->boundingRadius();
        for (int k = 0; k < 2000; ++k)
        {
            const Eigen::Vector3d x(rng.uniformReal(-2.5 * r, 2.5 * r), rng.uniformReal(-2.5 * r, 2.5 * r),
                                    rng.uniformReal(-2.5 * r, 2.5 * r));
            const double sd = p->signedDistance(x), lb = p->distanceLowerBound(x);
            if (sd > 0.0)
            {
                EXPECT_LE(lb, sd + 1e-12) << c.name;
            }
            else
            {
                EXPECT_LE(lb, 0.0) << c.name;
            }
            if (c.type == ShapeType::Sphere || c.type == ShapeType::Box || c.type == ShapeType::Capsule)
            {
                EXPECT_EQ(lb, sd) << c.name;
            }
        }
    }
    ShapeSpec spec;
    spec.type = ShapeType::Ellipsoid;
    spec.dimensions = {0.06, 0.04, 0.03};
    const PrimitivePtr e = Primitive::create(spec);
    EXPECT_NEAR(e->distanceLowerBound(Eigen::Vector3d(0, 0, 0.05)), 0.02, 1e-12);
    spec.type = ShapeType::TruncatedCone;
    spec.dimensions = {0.1, 0.04, 0.02};
    const PrimitivePtr f = Primitive::create(spec);
    const Eigen::Vector3d abovePlate(0.005, 0.0, 0.08);  // above the top face
    EXPECT_NEAR(f->distanceLowerBound(abovePlate), f->signedDistance(abovePlate), 1e-12);
}

TEST(ConvexPolyhedron, MatchesTheBoxItsCornersSpan)
{
    // the hull of a box's corners (plus points inside it) answers every query as BoxPrimitive does, on faces,
    // edges and corners alike
    std::vector<Eigen::Vector3d> v = ompl_grasp_test::boxCorners(0.07, 0.05, 0.12);
    v.emplace_back(0.01, -0.01, 0.02);  // inside: not a hull vertex
    v.push_back(v.front());             // a duplicate
    const ConvexPolyhedronPrimitive poly(v);
    const BoxPrimitive box(0.07, 0.05, 0.12);
    EXPECT_EQ(poly.hullVertices().size(), 8u);
    ASSERT_EQ(poly.faces().size(), 6u);
    for (const auto &f : poly.faces())
        EXPECT_EQ(f.polygon.size(), 4u);
    EXPECT_NEAR(poly.volume(), box.volume(), 1e-15);
    EXPECT_NEAR(poly.surfaceArea(), box.surfaceArea(), 1e-15);
    EXPECT_LT(poly.centerOfMass().norm(), 1e-15);
    EXPECT_NEAR(poly.characteristicLength(), box.characteristicLength(), 1e-15);
    ompl::RNG rng(5);
    std::vector<Eigen::Vector3d> queries;
    for (int i = 0; i < 3000; ++i)
        queries.emplace_back(rng.uniformReal(-0.1, 0.1), rng.uniformReal(-0.1, 0.1), rng.uniformReal(-0.1, 0.1));
    for (double x : {-0.035, 0.035})  // on the edges and corners
        for (double y : {-0.025, 0.0, 0.025})
            for (double z : {-0.06, 0.06})
                queries.emplace_back(x, y, z);
    for (const Eigen::Vector3d &q : queries)
    {
        Eigen::Vector3d np, nb;
        const Eigen::Vector3d cp = poly.closestSurfacePoint(q, &np), cb = box.closestSurfacePoint(q, &nb);
        EXPECT_NEAR(poly.signedDistance(q), box.signedDistance(q), 1e-12) << q.transpose();
        EXPECT_NEAR((cp - q).norm(), (cb - q).norm(), 1e-12) << q.transpose();
        if (box.signedDistance(q) > 0.0 || std::abs(box.signedDistance(q)) < 1e-12)
        {
            EXPECT_LT((cp - cb).norm(), 1e-12) << q.transpose();  // unique outside
            EXPECT_LT((np - nb).norm(), 1e-9) << q.transpose();
        }
        EXPECT_LE(poly.distanceLowerBound(q), poly.signedDistance(q) + 1e-15);
    }
}

TEST(ConvexPolyhedron, MergesCoplanarTrianglesIntoConvexFaces)
{
    const ConvexPolyhedronPrimitive hex(ompl_grasp_test::prismVertices(6, 0.035, 0.12));
    ASSERT_EQ(hex.faces().size(), 8u);
    int hexagons = 0;
    for (const auto &f : hex.faces())
    {
        hexagons += f.polygon.size() == 6 ? 1 : 0;
        // counter-clockwise about the outward normal, on the plane
        for (std::size_t i = 0; i < f.polygon.size(); ++i)
        {
            const Eigen::Vector3d &a = f.polygon[i], &b = f.polygon[(i + 1) % f.polygon.size()];
            EXPECT_GT((a - f.centroid).cross(b - f.centroid).dot(f.normal), 0.0);
            EXPECT_NEAR(f.normal.dot(a) + f.offset, 0.0, 1e-15);
        }
    }
    EXPECT_EQ(hexagons, 2);
    EXPECT_GE(hex.faces()[0].area, hex.faces().back().area);  // largest first
    EXPECT_NEAR(hex.volume(), 1.5 * std::sqrt(3.0) * 0.035 * 0.035 * 0.12, 1e-15);
    // a ray from outside enters through the face it crosses
    double t = 0.0;
    Eigen::Vector3d n;
    ASSERT_TRUE(hex.rayEntry(Eigen::Vector3d(1.0, 0.0, 0.0), -Eigen::Vector3d::UnitX(), t, &n));
    EXPECT_NEAR(t, 1.0 - 0.035, 1e-12);  // a corner on +x
    ASSERT_TRUE(hex.rayEntry(Eigen::Vector3d(0.0, 0.0, 1.0), -Eigen::Vector3d::UnitZ(), t, &n));
    EXPECT_NEAR(t, 1.0 - 0.06, 1e-12);
    EXPECT_LT((n - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    EXPECT_FALSE(hex.rayEntry(Eigen::Vector3d(0.0, 1.0, 1.0), -Eigen::Vector3d::UnitZ(), t));
    EXPECT_FALSE(hex.rayEntry(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), t));  // from inside
    EXPECT_NEAR(hex.support(Eigen::Vector3d::UnitY()), 0.035 * std::sqrt(3.0) / 2.0, 1e-15);
    EXPECT_EQ(hex.describe().rfind("convex_polyhedron of 12 vertices, 8 faces", 0), 0u) << hex.describe();
}

TEST(ConvexPolyhedron, BadVerticesAreRejectedWithTheReason)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto make = [](std::vector<Eigen::Vector3d> v) { return ConvexPolyhedronPrimitive(std::move(v)); };
    EXPECT_ERROR_MATCHES(make({}), "ConvexPolyhedronPrimitive: convex_polyhedron needs 4 to 20000 vertices, got 0");
    EXPECT_ERROR_MATCHES(make({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}),
                         "needs 4 to 20000 vertices, got 3");
    std::vector<Eigen::Vector3d> v = ompl_grasp_test::boxCorners(0.1, 0.1, 0.1);
    v[3].y() = nan;
    EXPECT_ERROR_MATCHES(make(v), "convex_polyhedron vertex \\[3\\] is not finite");
    EXPECT_ERROR_MATCHES(make(std::vector<Eigen::Vector3d>(5, Eigen::Vector3d(0.1, 0.2, 0.3))),
                         "vertices are all the same point");
    EXPECT_ERROR_MATCHES(make({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 2.0 * Eigen::Vector3d::UnitX(),
                               3.0 * Eigen::Vector3d::UnitX()}),
                         "vertices are collinear");
    EXPECT_ERROR_MATCHES(make({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                               Eigen::Vector3d(1.0, 1.0, 0.0), Eigen::Vector3d(0.5, 0.2, 0.0)}),
                         "vertices are coplanar");
    EXPECT_ERROR_MATCHES(make(std::vector<Eigen::Vector3d>(kMaxPolyhedronVertices + 1, Eigen::Vector3d::Zero())),
                         "needs 4 to 20000 vertices, got 20001");
    ShapeSpec withDims(ShapeType::ConvexPolyhedron, {0.1});
    withDims.vertices = ompl_grasp_test::boxCorners(0.1, 0.1, 0.1);
    EXPECT_ERROR_MATCHES(Primitive::create(withDims), "convex_polyhedron takes vertices, not dimensions");
    ShapeSpec boxWithVertices(ShapeType::Box, {0.1, 0.1, 0.1});
    boxWithVertices.vertices = ompl_grasp_test::boxCorners(0.1, 0.1, 0.1);
    EXPECT_ERROR_MATCHES(Primitive::create(boxWithVertices), "box takes dimensions, not vertices");
}
