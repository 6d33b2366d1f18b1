/* ObjectAbstraction: category recognition on generated noisy primitives (complete and partial), meshes,
   decomposition of a non-convex object, the convex-polyhedron fallback, determinism and bad input. */
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/ObjectAbstraction.h"
#include "ompl_grasp/goals/Primitive.h"
#include "abstraction_cases.h"

using namespace ompl_grasp;

namespace
{
    const ShapeType kTypes[] = {ShapeType::Sphere,   ShapeType::Ellipsoid, ShapeType::Box,
                                ShapeType::Cylinder, ShapeType::Capsule,   ShapeType::Cone,
                                ShapeType::TruncatedCone};

    /** Expect \a fn to throw ompl_grasp::Error whose message contains \a fragment. */
    template <typename Fn>
    void expectError(Fn &&fn, const std::string &fragment)
    {
        try
        {
            fn();
            ADD_FAILURE() << "no ompl_grasp::Error thrown (expected one mentioning '" << fragment << "')";
        }
        catch (const Error &e)
        {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
                << "message '" << e.what() << "' does not mention '" << fragment << "'";
        }
    }

    bool isRevolved(ShapeType t)
    {
        return t == ShapeType::Cylinder || t == ShapeType::Capsule || t == ShapeType::Cone ||
               t == ShapeType::TruncatedCone;
    }

    std::string describe(const Abstraction &a)
    {
        std::string s = std::to_string(a.parts.size()) + " part(s):";
        for (const auto &p : a.parts)
            s += std::string(" ") + (p.convexPolyhedron ? "convex_polyhedron" : shapeTypeName(p.shape.type));
        s += "; candidates (rms/size, score):";
        for (const auto &c : a.candidates)
            s += std::string(" ") + shapeTypeName(c.shape.type) + " " + std::to_string(c.fitRms / a.size) + "/" +
                 std::to_string(c.score);
        return s;
    }
}  // namespace

// Complete noisy primitives (1 % of size Gaussian noise, random pose): the right category, every dimension within
// 5 %, the centre within 2 % of the size and (solids of revolution) the axis within 5 deg.
TEST(ObjectAbstraction, RecognisesCompleteNoisyPrimitives)
{
    const ObjectAbstractor abstractor;
    for (ShapeType type : kTypes)
    {
        ompl::RNG rng(500 + static_cast<int>(type));
        for (int i = 0; i < 4; ++i)
        {
            const ompl_grasp_test::AbstractionCase c = ompl_grasp_test::noisyPrimitive(type, false, rng);
            const Abstraction a = abstractor.abstract(c.cloud);
            SCOPED_TRACE(std::string(shapeTypeName(type)) + " case " + std::to_string(i) + ": " + describe(a));
            ASSERT_EQ(a.parts.size(), 1u);
            const AbstractionPart &part = a.parts[0];
            ASSERT_FALSE(part.convexPolyhedron);
            ASSERT_EQ(part.shape.type, type);
            EXPECT_LE(ompl_grasp_test::dimensionError(c.truth, part.shape), 0.05);
            EXPECT_LE((part.X_OP.translation() - c.X_OP.translation()).norm(), 0.02 * a.size);
            if (isRevolved(type))
            {
                EXPECT_GE(std::abs(part.X_OP.linear().col(2).dot(c.X_OP.linear().col(2))), std::cos(0.087));
            }
            EXPECT_LE(part.fitRms, 0.015 * a.size);
            EXPECT_EQ(part.pointCount, c.cloud.points.size());
        }
    }
}

// Partial views (10-30 % of the surface, on one side of a random plane, missing): the right category in at least
// 90 % of 35 objects (bench/bench_abstraction measures the rate on 1400).
TEST(ObjectAbstraction, RecognisesPartialNoisyPrimitives)
{
    const ObjectAbstractor abstractor;
    int right = 0, total = 0;
    for (ShapeType type : kTypes)
    {
        ompl::RNG rng(700 + static_cast<int>(type));
        for (int i = 0; i < 5; ++i)
        {
            const ompl_grasp_test::AbstractionCase c = ompl_grasp_test::noisyPrimitive(type, true, rng);
            const Abstraction a = abstractor.abstract(c.cloud);
            const bool ok = a.parts.size() == 1 && !a.parts[0].convexPolyhedron && a.parts[0].shape.type == type;
            if (!ok)
                std::printf("partial %s case %d: %s\n", shapeTypeName(type), i, describe(a).c_str());
            right += ok;
            ++total;
        }
    }
    EXPECT_GE(right, static_cast<int>(std::ceil(0.9 * total))) << right << " of " << total;
}

// Every category is tried: one candidate per category in ShapeType order, with finite errors; the chosen part is the
// candidate with the lowest score.
TEST(ObjectAbstraction, ListsOneCandidatePerCategory)
{
    ompl::RNG rng(11);
    const ompl_grasp_test::AbstractionCase c = ompl_grasp_test::noisyPrimitive(ShapeType::Cylinder, false, rng);
    const Abstraction a = ObjectAbstractor().abstract(c.cloud);
    ASSERT_EQ(a.candidates.size(), 7u);
    std::size_t best = 0;
    for (std::size_t i = 0; i < a.candidates.size(); ++i)
    {
        EXPECT_EQ(static_cast<std::size_t>(a.candidates[i].shape.type), i);
        EXPECT_TRUE(std::isfinite(a.candidates[i].fitRms));
        EXPECT_TRUE(std::isfinite(a.candidates[i].fitP95));
        EXPECT_TRUE(std::isfinite(a.candidates[i].score));
        EXPECT_LE(a.candidates[i].fitRms, a.candidates[i].fitP95 * 2.0 + 1e-12);
        EXPECT_NO_THROW(a.candidates[i].shape.validate());
        if (a.candidates[i].score < a.candidates[best].score)
            best = i;
    }
    ASSERT_EQ(a.parts.size(), 1u);
    EXPECT_EQ(a.parts[0].shape.type, a.candidates[best].shape.type);
    EXPECT_EQ(a.parts[0].shape.dimensions, a.candidates[best].shape.dimensions);
    EXPECT_GT(a.time, 0.0);
    EXPECT_GT(a.size, 0.0);
}

// A thin but not flat object (a 2 mm sheet) is accepted: a thin box.
TEST(ObjectAbstraction, ThinSheetIsAThinBox)
{
    ShapeSpec sheet;
    sheet.type = ShapeType::Box;
    sheet.dimensions = {0.1, 0.08, 0.002};
    const PrimitivePtr prim = Primitive::create(sheet);
    ompl::RNG rng(9);
    PointCloud cloud;
    for (int i = 0; i < 2000; ++i)
        cloud.points.push_back(prim->sampleSurface(rng));
    const Abstraction a = ObjectAbstractor().abstract(cloud);
    SCOPED_TRACE(describe(a));
    ASSERT_EQ(a.parts.size(), 1u);
    ASSERT_FALSE(a.parts[0].convexPolyhedron);
    ASSERT_EQ(a.parts[0].shape.type, ShapeType::Box);
    EXPECT_LE(ompl_grasp_test::dimensionError(sheet, a.parts[0].shape), 0.05);
}

// A mesh: area-uniform samples of its surface are fitted, its vertices give the hull.
TEST(ObjectAbstraction, MeshCylinderInAPose)
{
    TriangleMesh mesh = ompl_grasp_test::cylinderMesh(0.12, 0.03, 64, 6);
    ompl::RNG rng(5);
    const Eigen::Isometry3d X = ompl_grasp_test::randomPose(rng);
    for (auto &v : mesh.vertices)
        v = X * v;
    const Abstraction a = ObjectAbstractor().abstract(mesh);
    SCOPED_TRACE(describe(a));
    ASSERT_EQ(a.parts.size(), 1u);
    ASSERT_FALSE(a.parts[0].convexPolyhedron);
    ASSERT_EQ(a.parts[0].shape.type, ShapeType::Cylinder);
    EXPECT_NEAR(a.parts[0].shape.dimensions[0], 0.12, 0.002);
    EXPECT_NEAR(a.parts[0].shape.dimensions[1], 0.03, 0.001);  // a 64-gon: between the in- and circumradius
    EXPECT_GE(std::abs(a.parts[0].X_OP.linear().col(2).dot(X.linear().col(2))), std::cos(0.01));
    EXPECT_LE((a.parts[0].X_OP.translation() - X.translation()).norm(), 0.001);
    EXPECT_EQ(a.pointCount, AbstractionOptions().surfacePoints);
    // the hull's vertices are the rim vertices (the cap centres lie inside the caps)
    EXPECT_EQ(a.hullVertices.size(), 2u * 64u);
}

// Real files: a triangle soup (no shared vertices, every other triangle wound the other way) samples the same surface;
// a mug shipped as two overlapping pieces (body and handle) in one mesh decomposes.
TEST(ObjectAbstraction, TriangleSoupAndOverlappingPieces)
{
    const TriangleMesh welded = ompl_grasp_test::cylinderMesh(0.08, 0.05, 48, 4);
    TriangleMesh soup;
    for (std::size_t t = 0; t < welded.triangles.size(); ++t)
    {
        const Eigen::Vector3i &tri = welded.triangles[t];
        const int base = static_cast<int>(soup.vertices.size());
        for (int j = 0; j < 3; ++j)
            soup.vertices.push_back(welded.vertices[tri[j]]);
        soup.triangles.push_back(t % 2 ? Eigen::Vector3i(base, base + 2, base + 1)
                                       : Eigen::Vector3i(base, base + 1, base + 2));
    }
    const Abstraction a = ObjectAbstractor().abstract(soup);
    const Abstraction b = ObjectAbstractor().abstract(welded);
    ASSERT_EQ(a.parts.size(), 1u);
    ASSERT_EQ(a.parts[0].shape.type, ShapeType::Cylinder);
    // the same triangles: samples on the same triangles (at other places where the winding differs)
    for (std::size_t i = 0; i < 2; ++i)
        EXPECT_NEAR(a.parts[0].shape.dimensions[i], b.parts[0].shape.dimensions[i], 1e-4);
    EXPECT_EQ(a.hullVertices.size(), b.hullVertices.size());

    const TriangleMesh mug = ompl_grasp_test::mugMesh(48, 10, 40, 12);
    const Abstraction m = ObjectAbstractor().abstract(mug);
    SCOPED_TRACE(describe(m));
    ASSERT_GE(m.parts.size(), 2u);
    std::size_t body = 0;
    for (std::size_t i = 1; i < m.parts.size(); ++i)
        if (m.parts[i].pointCount > m.parts[body].pointCount)
            body = i;
    ASSERT_EQ(m.parts[body].shape.type, ShapeType::Cylinder);
    EXPECT_NEAR(m.parts[body].shape.dimensions[1], 0.04, 0.002);
}

// Errors and tolerances are relative to the object's size: the same object at 1/100 and 100 times the size.
TEST(ObjectAbstraction, ScaleInvariant)
{
    ompl::RNG rng(13);
    const ompl_grasp_test::AbstractionCase c = ompl_grasp_test::noisyPrimitive(ShapeType::Capsule, false, rng);
    const Abstraction ref = ObjectAbstractor().abstract(c.cloud);
    ASSERT_EQ(ref.parts[0].shape.type, ShapeType::Capsule);
    for (double scale : {0.01, 100.0})
    {
        PointCloud scaled = c.cloud;
        for (auto &p : scaled.points)
            p *= scale;
        const Abstraction a = ObjectAbstractor().abstract(scaled);
        ASSERT_EQ(a.parts.size(), 1u);
        ASSERT_EQ(a.parts[0].shape.type, ShapeType::Capsule) << "scale " << scale;
        for (std::size_t i = 0; i < 2; ++i)
            EXPECT_NEAR(a.parts[0].shape.dimensions[i], scale * ref.parts[0].shape.dimensions[i],
                        1e-3 * scale * ref.size);
    }
}

// A mug (cylinder body and a half-torus handle) is non-convex: at least two parts, the largest a cylinder of the
// body's radius.
TEST(ObjectAbstraction, MugDecomposesIntoParts)
{
    ompl::RNG rng(3);
    const PointCloud mug = ompl_grasp_test::mugCloud(rng);
    const Abstraction a = ObjectAbstractor().abstract(mug);
    SCOPED_TRACE(describe(a));
    ASSERT_GE(a.parts.size(), 2u);
    ASSERT_LE(a.parts.size(), 3u);
    std::size_t body = 0;
    for (std::size_t i = 1; i < a.parts.size(); ++i)
        if (a.parts[i].pointCount > a.parts[body].pointCount)
            body = i;
    ASSERT_FALSE(a.parts[body].convexPolyhedron);
    ASSERT_EQ(a.parts[body].shape.type, ShapeType::Cylinder);
    EXPECT_NEAR(a.parts[body].shape.dimensions[1], 0.04, 0.002);
    EXPECT_NEAR(a.parts[body].shape.dimensions[0], 0.10, 0.005);
    std::size_t points = 0;
    for (const auto &p : a.parts)
        points += p.pointCount;
    EXPECT_EQ(points, a.pointCount);

    // maxParts 1: no decomposition; nothing fits the whole mug, so it is its convex hull
    AbstractionOptions single;
    single.maxParts = 1;
    const Abstraction one = ObjectAbstractor(single).abstract(mug);
    ASSERT_EQ(one.parts.size(), 1u);
    EXPECT_TRUE(one.parts[0].convexPolyhedron);

    // parts below minPartSize are dropped, the largest is kept
    AbstractionOptions coarse;
    coarse.minPartSize = 0.5;
    const Abstraction kept = ObjectAbstractor(coarse).abstract(mug);
    ASSERT_EQ(kept.parts.size(), 1u);
    EXPECT_EQ(kept.parts[0].shape.type, ShapeType::Cylinder);
}

// A random convex polyhedron with few faces fits no primitive: the convex hull is the abstraction.
TEST(ObjectAbstraction, ConvexBlobBecomesAConvexPolyhedron)
{
    ompl::RNG rng(21);
    for (int i = 0; i < 3; ++i)
    {
        const PointCloud blob = ompl_grasp_test::convexBlob(rng);
        const Abstraction a = ObjectAbstractor().abstract(blob);
        SCOPED_TRACE("blob " + std::to_string(i) + ": " + describe(a));
        ASSERT_EQ(a.parts.size(), 1u);
        ASSERT_TRUE(a.parts[0].convexPolyhedron);
        EXPECT_GE(a.parts[0].vertices.size(), 4u);
        EXPECT_EQ(a.parts[0].vertices.size(), a.hullVertices.size());
        EXPECT_TRUE(a.parts[0].X_OP.isApprox(Eigen::Isometry3d::Identity()));
        // the points lie on their hull: tiny distance
        EXPECT_LE(a.parts[0].fitRms, 1e-3 * a.size);
        // hull vertices are input points
        for (const auto &v : a.hullVertices)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (const auto &p : blob.points)
                nearest = std::min(nearest, (p - v).norm());
            EXPECT_LE(nearest, 1e-12);
        }
    }
}

// Same input, same options: the same result, also from two threads at once (no shared mutable state); another
// seed samples differently.
TEST(ObjectAbstraction, DeterministicAndThreadSafe)
{
    TriangleMesh mesh = ompl_grasp_test::cylinderMesh(0.1, 0.04, 32, 3);
    const ObjectAbstractor abstractor;
    const Abstraction first = abstractor.abstract(mesh);
    Abstraction fromThreads[2];
    std::thread t0([&] { fromThreads[0] = abstractor.abstract(mesh); });
    std::thread t1([&] { fromThreads[1] = abstractor.abstract(mesh); });
    t0.join();
    t1.join();
    for (const Abstraction &other : {abstractor.abstract(mesh), ObjectAbstractor().abstract(mesh), fromThreads[0],
                                     fromThreads[1]})
    {
        ASSERT_EQ(other.parts.size(), first.parts.size());
        EXPECT_EQ(other.parts[0].shape.dimensions, first.parts[0].shape.dimensions);
        EXPECT_TRUE(other.parts[0].X_OP.isApprox(first.parts[0].X_OP, 0.0));
        EXPECT_EQ(other.parts[0].fitRms, first.parts[0].fitRms);
        for (std::size_t i = 0; i < first.candidates.size(); ++i)
            EXPECT_EQ(other.candidates[i].score, first.candidates[i].score);
    }
    AbstractionOptions seeded;
    seeded.seed = 2;
    const Abstraction other = ObjectAbstractor(seeded).abstract(mesh);
    EXPECT_NE(other.parts[0].fitRms, first.parts[0].fitRms);
    EXPECT_EQ(other.parts[0].shape.type, ShapeType::Cylinder);
}

TEST(ObjectAbstraction, RejectsBadMeshes)
{
    const ObjectAbstractor abstractor;
    TriangleMesh good = ompl_grasp_test::cylinderMesh(0.1, 0.04, 16, 2);
    expectError([&] { abstractor.abstract(TriangleMesh()); }, "no vertices");
    {
        TriangleMesh m = good;
        m.triangles.clear();
        expectError([&] { abstractor.abstract(m); }, "no triangles");
    }
    {
        TriangleMesh m = good;
        m.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
        expectError([&] { abstractor.abstract(m); }, "vertices[3] is not finite");
        m.vertices[3].y() = std::numeric_limits<double>::infinity();
        expectError([&] { abstractor.abstract(m); }, "vertices[3] is not finite");
    }
    {
        TriangleMesh m = good;
        m.triangles[5][2] = static_cast<int>(m.vertices.size());
        expectError([&] { abstractor.abstract(m); }, "triangles[5] index 2");
        m.triangles[5][2] = -1;
        expectError([&] { abstractor.abstract(m); }, "out of range");
    }
    {
        TriangleMesh m = good;
        m.triangles[4][1] = m.triangles[4][0];
        expectError([&] { abstractor.abstract(m); }, "triangles[4] repeats a vertex");
    }
    {
        // zero area: all vertices on a line
        TriangleMesh m;
        for (int i = 0; i < 4; ++i)
            m.vertices.emplace_back(0.01 * i, 0.0, 0.0);
        m.triangles = {{0, 1, 2}, {1, 2, 3}};
        expectError([&] { abstractor.abstract(m); }, "zero surface area");
    }
    {
        TriangleMesh m = good;
        m.triangles.resize(kMaxMeshTriangles + 1, m.triangles[0]);
        expectError([&] { abstractor.abstract(m); }, "more than the limit");
    }
    {
        // coplanar: a flat square of two triangles
        TriangleMesh m;
        m.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}, {0, 0.1, 0}};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        expectError([&] { abstractor.abstract(m); }, "coplanar");
    }
}

TEST(ObjectAbstraction, RejectsBadPointClouds)
{
    const ObjectAbstractor abstractor;
    expectError([&] { abstractor.abstract(PointCloud()); }, "a fit needs at least 10");
    ompl::RNG rng(1);
    PointCloud few;
    for (std::size_t i = 0; i + 1 < kMinAbstractionPoints; ++i)
        few.points.push_back(sampleUnitVector(rng));
    expectError([&] { abstractor.abstract(few); }, "has 9 points");
    few.points.push_back(sampleUnitVector(rng));
    EXPECT_NO_THROW(abstractor.abstract(few));  // 10 points on a sphere: enough

    PointCloud cloud = ompl_grasp_test::noisyPrimitive(ShapeType::Box, false, rng, 200).cloud;
    cloud.points[17].z() = std::numeric_limits<double>::quiet_NaN();
    expectError([&] { abstractor.abstract(cloud); }, "points[17] is not finite");
    cloud.points[17].z() = -std::numeric_limits<double>::infinity();
    expectError([&] { abstractor.abstract(cloud); }, "points[17] is not finite");

    PointCloud line, plane, same;
    for (int i = 0; i < 50; ++i)
    {
        line.points.emplace_back(0.3 + 0.01 * i, 0.2 + 0.02 * i, -0.005 * i);
        plane.points.emplace_back(rng.uniformReal(-0.1, 0.1), rng.uniformReal(-0.1, 0.1), 0.5);
        same.points.emplace_back(0.1, 0.2, 0.3);
    }
    expectError([&] { abstractor.abstract(line); }, "collinear");
    expectError([&] { abstractor.abstract(plane); }, "coplanar");
    expectError([&] { abstractor.abstract(same); }, "coincide");
}

TEST(ObjectAbstraction, OptionsValidateNamesTheField)
{
    EXPECT_NO_THROW(AbstractionOptions().validate());
    auto expectField = [](const std::string &field, auto mutate)
    {
        AbstractionOptions o;
        mutate(o);
        expectError([&] { o.validate(); }, "AbstractionOptions." + field);
        expectError([&] { ObjectAbstractor a(o); }, "AbstractionOptions." + field);
    };
    expectField("surfacePoints", [](AbstractionOptions &o) { o.surfacePoints = 9; });
    expectField("surfacePoints", [](AbstractionOptions &o) { o.surfacePoints = 2000000; });
    expectField("refinePoints", [](AbstractionOptions &o) { o.refinePoints = 3; });
    expectField("maxIterations", [](AbstractionOptions &o) { o.maxIterations = 0; });
    expectField("maxRms", [](AbstractionOptions &o) { o.maxRms = 0.0; });
    expectField("maxP95", [](AbstractionOptions &o) { o.maxP95 = std::numeric_limits<double>::quiet_NaN(); });
    expectField("complexityWeight", [](AbstractionOptions &o) { o.complexityWeight = -0.1; });
    expectField("volumeWeight",
                [](AbstractionOptions &o) { o.volumeWeight = std::numeric_limits<double>::infinity(); });
    expectField("outlierFraction", [](AbstractionOptions &o) { o.outlierFraction = 0.5; });
    expectField("robustScale", [](AbstractionOptions &o) { o.robustScale = 0.0; });
    expectField("robustScale", [](AbstractionOptions &o) { o.robustScale = std::numeric_limits<double>::quiet_NaN(); });
    expectField("maxParts", [](AbstractionOptions &o) { o.maxParts = 0; });
    expectField("minPartSize", [](AbstractionOptions &o) { o.minPartSize = -0.01; });
    expectField("concavityFraction", [](AbstractionOptions &o) { o.concavityFraction = 1.0; });
    expectField("concavityDepth", [](AbstractionOptions &o) { o.concavityDepth = 0.0; });
    expectField("splitGain", [](AbstractionOptions &o) { o.splitGain = 1.5; });
    expectField("cutPositions", [](AbstractionOptions &o) { o.cutPositions = 0; });
}
