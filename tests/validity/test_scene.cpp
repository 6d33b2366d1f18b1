/* Tests for the scene loader (validity/Scene.h) and the bundled scenes (scenes/). */
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/Scene.h"

#ifndef OMPL_GRASP_SOURCE_DIR
#error "OMPL_GRASP_SOURCE_DIR must be defined (the repository root)"
#endif

using namespace ompl_grasp;

namespace
{
    const std::string kSourceDir = OMPL_GRASP_SOURCE_DIR;

    const std::vector<std::string> kBundledScenes = {
        "scenes/motion_bench_maker/table.yaml", "scenes/motion_bench_maker/box.yaml",
        "scenes/motion_bench_maker/bookshelf_small.yaml", "scenes/shape_sphere.yaml",
        "scenes/shape_ellipsoid.yaml", "scenes/shape_box.yaml", "scenes/shape_cylinder.yaml",
        "scenes/shape_capsule.yaml", "scenes/shape_cone.yaml", "scenes/shape_truncated_cone.yaml",
    };

    // WAM figures (shared/facts/robot-facts.md) used to check the bundled base poses.
    constexpr double kShoulderHeight = 0.346;  // J1/J2 intersection above the base (m)
    constexpr double kBaseRadius = 0.12;       // base footprint cylinder (m)
    constexpr double kBaseClearance = 0.1;     // required gap between the footprint and any object (m)
    const double kLower[7] = {-2.6, -2.0, -2.8, -0.9, -4.76, -1.6, -3.0};
    const double kUpper[7] = {2.6, 2.0, 2.8, 3.1, 1.24, 1.6, 3.0};

    std::string path(const std::string &relative)
    {
        return kSourceDir + "/" + relative;
    }

    /// Runs \a f, which must throw ompl_grasp::Error whose message contains every string in \a parts.
    void expectError(const std::function<void()> &f, const std::vector<std::string> &parts)
    {
        try
        {
            f();
            ADD_FAILURE() << "no ompl_grasp::Error thrown; expected a message containing '" << parts.front() << "'";
        }
        catch (const Error &e)
        {
            const std::string what = e.what();
            for (const auto &p : parts)
                EXPECT_NE(what.find(p), std::string::npos) << "message: " << what << "\nmissing: " << p;
        }
    }

    /// One collision object in YAML flow style.
    std::string object(const std::string &id, const std::string &primitives = "[{type: box, dimensions: [0.1, 0.2, 0.3]}]",
                       const std::string &poses = "[{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]",
                       const std::string &extra = "", const std::string &header = "{frame_id: base_link}")
    {
        return "{id: " + id + ", header: " + header + ", primitives: " + primitives + ", primitive_poses: " + poses +
               (extra.empty() ? "" : ", " + extra) + "}";
    }

    /// A scene document with the given objects and (optional) ompl_grasp block body in flow style.
    std::string document(const std::vector<std::string> &objects, const std::string &block = "")
    {
        std::string text = "world:\n  collision_objects:\n";
        for (const auto &o : objects)
            text += "    - " + o + "\n";
        if (!block.empty())
            text += "ompl_grasp: " + block + "\n";
        return text;
    }

    /// One primitive with the given type and dimensions, at the origin.
    std::string withPrimitive(const std::string &type, const std::string &dims)
    {
        return document({object("A", "[{type: " + type + ", dimensions: " + dims + "}]")});
    }

    /// One box with the given pose.
    std::string withPose(const std::string &position, const std::string &orientation)
    {
        return document({object("A", "[{type: box, dimensions: [0.1, 0.2, 0.3]}]",
                                "[{position: " + position + ", orientation: " + orientation + "}]")});
    }

    /// Horizontal distance from point (x, y) to the world-frame bounding box footprint of a primitive.
    double footprintDistance(const ScenePrimitive &p, double x, double y)
    {
        const Eigen::Vector3d half = p.X_WS.rotation().cwiseAbs() * shapeHalfExtents(p.shape);
        const Eigen::Vector3d c = p.X_WS.translation();
        const double dx = std::max(0.0, std::abs(x - c.x()) - half.x());
        const double dy = std::max(0.0, std::abs(y - c.y()) - half.y());
        return std::hypot(dx, dy);
    }

    void expectSameScene(const Scene &a, const Scene &b)
    {
        ASSERT_EQ(a.objects.size(), b.objects.size());
        for (std::size_t i = 0; i < a.objects.size(); ++i)
        {
            const SceneObject &oa = a.objects[i], &ob = b.objects[i];
            EXPECT_EQ(oa.id, ob.id);
            ASSERT_EQ(oa.primitives.size(), ob.primitives.size()) << oa.id;
            for (std::size_t j = 0; j < oa.primitives.size(); ++j)
            {
                const ScenePrimitive &pa = oa.primitives[j], &pb = ob.primitives[j];
                EXPECT_EQ(pa.shape.type, pb.shape.type) << oa.id;
                EXPECT_EQ(pa.shape.dimensions, pb.shape.dimensions) << oa.id;
                EXPECT_EQ(pa.shape.vertices, pb.shape.vertices) << oa.id;
                EXPECT_LE((pa.X_WS.matrix() - pb.X_WS.matrix()).cwiseAbs().maxCoeff(), 1e-12) << oa.id;
            }
        }
        ASSERT_EQ(a.basePose.has_value(), b.basePose.has_value());
        if (a.basePose)
        {
            EXPECT_EQ(a.basePose->x, b.basePose->x);
            EXPECT_EQ(a.basePose->y, b.basePose->y);
            EXPECT_EQ(a.basePose->z, b.basePose->z);
            EXPECT_EQ(a.basePose->yaw, b.basePose->yaw);
        }
        EXPECT_EQ(a.handYaw, b.handYaw);
        EXPECT_EQ(a.target, b.target);
        EXPECT_EQ(a.start, b.start);
    }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Valid input

TEST(Shape, HalfExtentsPerTypeAndBadInput)
{
    auto he = [](ShapeType t, std::vector<double> d) { return shapeHalfExtents(ShapeSpec{t, std::move(d)}); };
    EXPECT_TRUE(he(ShapeType::Box, {0.1, 0.2, 0.3}).isApprox(Eigen::Vector3d(0.05, 0.1, 0.15)));
    EXPECT_TRUE(he(ShapeType::Sphere, {0.04}).isApprox(Eigen::Vector3d::Constant(0.04)));
    EXPECT_TRUE(he(ShapeType::Cylinder, {0.12, 0.03}).isApprox(Eigen::Vector3d(0.03, 0.03, 0.06)));
    EXPECT_TRUE(he(ShapeType::Cone, {0.1, 0.04}).isApprox(Eigen::Vector3d(0.04, 0.04, 0.05)));
    EXPECT_TRUE(he(ShapeType::Ellipsoid, {0.05, 0.03, 0.02}).isApprox(Eigen::Vector3d(0.05, 0.03, 0.02)));
    EXPECT_TRUE(he(ShapeType::Capsule, {0.1, 0.02}).isApprox(Eigen::Vector3d(0.02, 0.02, 0.07)));
    EXPECT_TRUE(he(ShapeType::TruncatedCone, {0.1, 0.02, 0.04}).isApprox(Eigen::Vector3d(0.04, 0.04, 0.05)));
    EXPECT_THROW(he(ShapeType::Box, {0.1, 0.0, 0.3}), Error);
    EXPECT_THROW(he(ShapeType::Sphere, {std::nan("")}), Error);
}

TEST(Scene, ParsesMotionBenchMakerFormat)
{
    const Scene s = loadScene(path("scenes/motion_bench_maker/table.yaml"));
    EXPECT_EQ(s.source, path("scenes/motion_bench_maker/table.yaml"));
    ASSERT_EQ(s.objects.size(), 12u);
    const SceneObject &can = s.object("Can1");
    ASSERT_EQ(can.primitives.size(), 1u);
    EXPECT_EQ(can.primitives[0].shape.type, ShapeType::Cylinder);
    EXPECT_EQ(can.primitives[0].shape.dimensions, (std::vector<double>{0.12, 0.03}));
    EXPECT_TRUE(can.primitives[0].X_WS.translation().isApprox(Eigen::Vector3d(0.85, 0, 0.8)));
    EXPECT_TRUE(can.primitives[0].X_WS.rotation().isIdentity(1e-15));
    // "id: Object1  " in the file: plain scalars are trimmed.
    EXPECT_NE(s.findObject("Object1"), nullptr);
    ASSERT_TRUE(s.basePose && s.target && s.start && s.handYaw);
    EXPECT_EQ(*s.target, "Can1");
    EXPECT_EQ(*s.handYaw, 0.0);
}

TEST(Scene, NormalisesNearlyUnitQuaternion)
{
    // box.yaml's side_cap has orientation [0, 0.383, 0, 0.924] (norm ~1.00025): 45 deg about y.
    const Scene s = loadScene(path("scenes/motion_bench_maker/box.yaml"));
    const Eigen::Matrix3d R = s.object("side_cap").primitives[0].X_WS.rotation();
    EXPECT_LE((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_LE((R - expected).cwiseAbs().maxCoeff(), 1e-3);
    // The id "base " in the file is trimmed to "base".
    EXPECT_NE(s.findObject("base"), nullptr);
}

TEST(Scene, QuaternionNormTolerance)
{
    EXPECT_NO_THROW(parseScene(withPose("[0, 0, 0]", "[0, 0, 0, 1.0009]")));
    EXPECT_NO_THROW(parseScene(withPose("[0, 0, 0]", "[0, 0, 0, 0.9991]")));
    expectError([] { parseScene(withPose("[0, 0, 0]", "[0, 0, 0, 1.0011]")); }, {"non-unit quaternion"});
    const Scene s = parseScene(withPose("[0, 0, 0]", "[0, 0, 0.7071, 0.7075]"));
    const Eigen::Matrix3d R = s.objects[0].primitives[0].X_WS.rotation();
    EXPECT_LE((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Scene, MissingHeaderMeansWorldFrame)
{
    const Scene s = parseScene(
        "world:\n  collision_objects:\n"
        "    - {id: A, primitives: [{type: sphere, dimensions: [0.1]}],"
        " primitive_poses: [{position: [1, 2, 3], orientation: [0, 0, 0, 1]}]}\n"
        "    - {id: B, header: {}, primitives: [{type: sphere, dimensions: [0.1]}],"
        " primitive_poses: [{position: [1, 2, 3], orientation: [0, 0, 0, 1]}]}\n");
    ASSERT_EQ(s.objects.size(), 2u);
    EXPECT_TRUE(s.objects[0].primitives[0].X_WS.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
    EXPECT_FALSE(s.basePose || s.handYaw || s.target || s.start);
    EXPECT_EQ(s.source, "<string>");
}

TEST(Scene, SeveralPrimitivesAndAllShapeTypes)
{
    const Scene s = parseScene(document({object(
        "Multi",
        "[{type: box, dimensions: [0.1, 0.2, 0.3]}, {type: sphere, dimensions: [0.1]},"
        " {type: cylinder, dimensions: [0.2, 0.05]}, {type: cone, dimensions: [0.2, 0.05]},"
        " {type: ellipsoid, dimensions: [0.1, 0.05, 0.03]}, {type: capsule, dimensions: [0.08, 0.03]},"
        " {type: truncated_cone, dimensions: [0.12, 0.045, 0]}]",
        "[{position: [0, 0, 0], orientation: [0, 0, 0, 1]}, {position: [1, 0, 0], orientation: [0, 0, 0, 1]},"
        " {position: [2, 0, 0], orientation: [0, 0, 0, 1]}, {position: [3, 0, 0], orientation: [0, 0, 0, 1]},"
        " {position: [4, 0, 0], orientation: [0, 0, 0, 1]}, {position: [5, 0, 0], orientation: [0, 0, 0, 1]},"
        " {position: [6, 0, 0], orientation: [0, 0, 0, 1]}]")}));
    ASSERT_EQ(s.objects.size(), 1u);
    const auto &prims = s.objects[0].primitives;
    ASSERT_EQ(prims.size(), 7u);
    const ShapeType types[] = {ShapeType::Box,       ShapeType::Sphere,  ShapeType::Cylinder,     ShapeType::Cone,
                               ShapeType::Ellipsoid, ShapeType::Capsule, ShapeType::TruncatedCone};
    for (std::size_t j = 0; j < 7; ++j)
    {
        EXPECT_EQ(prims[j].shape.type, types[j]);
        EXPECT_DOUBLE_EQ(prims[j].X_WS.translation().x(), static_cast<double>(j));
    }
}

TEST(Scene, ConvexPolyhedronTakesVerticesAndRoundTrips)
{
    const Scene s = parseScene(document({object(
        "Wedge",
        "[{type: convex_polyhedron, vertices: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], {x: 0, y: 0, z: 0.1},"
        " [0.01, 0.01, 0.01]]}]",
        "[{position: [1, 0, 0], orientation: [0, 0, 0, 1]}]")}));
    const ShapeSpec &shape = s.objects[0].primitives[0].shape;
    EXPECT_EQ(shape.type, ShapeType::ConvexPolyhedron);
    EXPECT_TRUE(shape.dimensions.empty());
    ASSERT_EQ(shape.vertices.size(), 5u);
    EXPECT_EQ(shape.vertices[3], Eigen::Vector3d(0, 0, 0.1));
    expectSameScene(s, parseScene(sceneToYaml(s)));
}

TEST(SceneErrors, BadConvexPolyhedra)
{
    auto with = [](const std::string &primitive)
    {
        return document({object("P", "[" + primitive + "]", "[{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]")});
    };
    const char *const field = "collision_objects[0].primitives[0]";
    expectError([&] { parseScene(with("{type: convex_polyhedron}")); },
                {std::string(field) + ".vertices", "missing"});
    expectError([&] { parseScene(with("{type: convex_polyhedron, dimensions: [1], vertices: []}")); },
                {std::string(field) + ".dimensions", "takes vertices, not dimensions"});
    expectError([&] { parseScene(with("{type: box, dimensions: [1, 1, 1], vertices: [[0, 0, 0]]}")); },
                {std::string(field) + ".vertices", "only a convex_polyhedron takes vertices"});
    expectError([&] { parseScene(with("{type: convex_polyhedron, vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}")); },
                {std::string(field) + ".vertices", "needs 4 to 20000 vertices, got 3"});
    expectError([&]
                { parseScene(with("{type: convex_polyhedron, vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]}")); },
                {std::string(field) + ".vertices", "coplanar"});
    expectError([&]
                { parseScene(with("{type: convex_polyhedron, vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, .nan, 1]]}")); },
                {std::string(field) + ".vertices[3]", "finite"});
    expectError([&] { parseScene(with("{type: convex_polyhedron, vertices: [[0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]}")); },
                {std::string(field) + ".vertices[0]", "expected 3 values"});
}

TEST(Scene, AcceptsRosMessageStylePosesAndObjectPose)
{
    // Map-style position/orientation; the object pose (MoveIt >= 1.1) is composed with the primitive pose.
    const Scene s = parseScene(document({object(
        "A", "[{type: sphere, dimensions: [0.1]}]",
        "[{position: {x: 1, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}]",
        "pose: {position: [0, 0, 1], orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}")}));
    const Eigen::Vector3d p = s.objects[0].primitives[0].X_WS.translation();
    EXPECT_LE((p - Eigen::Vector3d(0, 1, 1)).norm(), 1e-12);
}

TEST(Scene, AcceptsOverlappingObjects)
{
    // bookshelf_small's cans sink 1 cm into the shelf board.
    const Scene s = loadScene(path("scenes/motion_bench_maker/bookshelf_small.yaml"));
    EXPECT_EQ(s.objects.size(), 7u);
    EXPECT_EQ(*s.target, "Can3");
}

TEST(Scene, ObjectLookup)
{
    const Scene s = parseScene(document({object("A"), object("B"), object("C")}), "mem.yaml");
    ASSERT_NE(s.findObject("B"), nullptr);
    EXPECT_EQ(s.findObject("B")->id, "B");
    EXPECT_EQ(s.findObject("D"), nullptr);
    EXPECT_EQ(&s.object("C"), &s.objects[2]);
    expectError([&] { s.object("D"); }, {"scene mem.yaml: unknown object id 'D' (known: A, B, C)"});
}

TEST(Scene, BasePoseToIsometry)
{
    const BasePose b{0.1, -0.2, 0.5, M_PI / 2};
    const Eigen::Isometry3d X_WB = b.toIsometry();
    EXPECT_LE((X_WB.translation() - Eigen::Vector3d(0.1, -0.2, 0.5)).norm(), 1e-15);
    // The base x axis points along world +y after a yaw of pi/2.
    EXPECT_LE((X_WB.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
    EXPECT_TRUE(BasePose{}.toIsometry().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(Scene, ProblemBlock)
{
    const Scene s = parseScene(document({object("A"), object("B")},
                                        "{base_pose: [0.1, 0.2, 0.3, 0.4], hand_yaw: 0.5, target: B,"
                                        " start: [0, -1.9, 0, 3.0, 0, 0, 0]}"));
    ASSERT_TRUE(s.basePose && s.handYaw && s.target && s.start);
    EXPECT_EQ(s.basePose->x, 0.1);
    EXPECT_EQ(s.basePose->y, 0.2);
    EXPECT_EQ(s.basePose->z, 0.3);
    EXPECT_EQ(s.basePose->yaw, 0.4);
    EXPECT_EQ(*s.handYaw, 0.5);
    EXPECT_EQ(*s.target, "B");
    EXPECT_EQ(*s.start, (std::vector<double>{0, -1.9, 0, 3.0, 0, 0, 0}));
}

TEST(Scene, RoundTripOfUnusualValues)
{
    Scene s;
    SceneObject o;
    o.id = "odd: id";  // needs quoting
    ScenePrimitive p;
    p.shape = {ShapeType::TruncatedCone, {0.1 + 0.2, 1e-5, 0.0}};
    p.X_WS = Eigen::Translation3d(-1e-300, 1.0 / 3.0, 12345.678) *
             Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 3).normalized());
    o.primitives = {p};
    s.objects = {o};
    SceneObject n = o;
    n.id = "null";  // must stay a string
    s.objects.push_back(n);
    s.target = "null";
    s.start = std::vector<double>{-0.0, 1e-17, M_PI, -M_PI, 2.0 / 3.0, 1e10, 0.1};
    const Scene back = parseScene(sceneToYaml(s));
    expectSameScene(s, back);
    EXPECT_FALSE(back.basePose || back.handYaw);
}

TEST(Scene, EmptyObjectListIsValid)
{
    const Scene s = parseScene("world:\n  collision_objects: []\n");
    EXPECT_TRUE(s.objects.empty());
    expectSameScene(s, parseScene(sceneToYaml(s)));
}

// ---------------------------------------------------------------------------------------------
// Bundled scenes

TEST(BundledScenes, RoundTrip)
{
    for (const auto &rel : kBundledScenes)
    {
        SCOPED_TRACE(rel);
        const Scene s = loadScene(path(rel));
        const std::string yaml = sceneToYaml(s);
        const Scene back = parseScene(yaml, "round-trip of " + rel);
        expectSameScene(s, back);
    }
}

TEST(BundledScenes, ProblemBlockIsSensible)
{
    for (const auto &rel : kBundledScenes)
    {
        SCOPED_TRACE(rel);
        const Scene s = loadScene(path(rel));
        ASSERT_TRUE(s.target.has_value());
        const SceneObject *target = s.findObject(*s.target);
        ASSERT_NE(target, nullptr);
        ASSERT_TRUE(s.start.has_value());
        ASSERT_EQ(s.start->size(), 7u);
        for (std::size_t i = 0; i < 7; ++i)
        {
            EXPECT_GT((*s.start)[i], kLower[i]) << "joint " << i + 1;
            EXPECT_LT((*s.start)[i], kUpper[i]) << "joint " << i + 1;
        }
        ASSERT_TRUE(s.basePose.has_value());
        const BasePose &b = *s.basePose;
        EXPECT_GE(b.z, 0.0);

        // The base footprint is clear of every object.
        for (const auto &o : s.objects)
            for (const auto &p : o.primitives)
                EXPECT_GE(footprintDistance(p, b.x, b.y) - kBaseRadius, kBaseClearance) << o.id;

        // The base faces the target, which is in comfortable reach of the shoulder.
        const Eigen::Vector3d pT = target->primitives[0].X_WS.translation();
        const Eigen::Vector3d shoulder(b.x, b.y, b.z + kShoulderHeight);
        const Eigen::Vector3d d = pT - shoulder;
        EXPECT_NEAR(b.yaw, std::atan2(d.y(), d.x()), 1e-9);
        const double horizontal = std::hypot(d.x(), d.y());
        EXPECT_GE(horizontal, 0.55);
        EXPECT_LE(horizontal, 0.75);
        EXPECT_LE(d.norm(), 0.9);  // reach of the grasp centre ~1.0 m
        // box.yaml: the can lies 0.45 m below the front wall's top; the shoulder must be well above it.
        const double maxDrop = rel.find("/box.yaml") != std::string::npos ? 0.7 : 0.3;
        EXPECT_LE(std::abs(d.z()), maxDrop);
    }
}

TEST(BundledScenes, ShapeScenesHaveTheirShape)
{
    const std::pair<const char *, ShapeType> shapes[] = {
        {"sphere", ShapeType::Sphere},     {"ellipsoid", ShapeType::Ellipsoid}, {"box", ShapeType::Box},
        {"cylinder", ShapeType::Cylinder}, {"capsule", ShapeType::Capsule},     {"cone", ShapeType::Cone},
        {"truncated_cone", ShapeType::TruncatedCone}, {"hex_prism", ShapeType::ConvexPolyhedron},
        {"wedge", ShapeType::ConvexPolyhedron},       {"pyramid_frustum", ShapeType::ConvexPolyhedron},
        {"random_hull", ShapeType::ConvexPolyhedron}};
    for (const auto &[name, type] : shapes)
    {
        SCOPED_TRACE(name);
        const Scene s = loadScene(path(std::string("scenes/shape_") + name + ".yaml"));
        const SceneObject &t = s.object("Target");
        ASSERT_EQ(t.primitives.size(), 1u);
        EXPECT_EQ(t.primitives[0].shape.type, type);
        // The target rests on the table top (upper surface z = 0.72).
        const Eigen::Vector3d half = t.primitives[0].X_WS.rotation().cwiseAbs() *
                                     shapeHalfExtents(t.primitives[0].shape);
        EXPECT_NEAR(t.primitives[0].X_WS.translation().z() - half.z(), 0.72, 1e-12);
        // The distractor is at least 0.2 m from the target (bounding boxes).
        const ScenePrimitive &dist = s.object("Distractor").primitives[0];
        const Eigen::Vector3d c = t.primitives[0].X_WS.translation();
        EXPECT_GE(footprintDistance(dist, c.x(), c.y()) - half.head<2>().maxCoeff(), 0.2);
    }
}

// ---------------------------------------------------------------------------------------------
// Bad input: every case throws ompl_grasp::Error naming the source and the field.

TEST(SceneErrors, MissingFile)
{
    expectError([] { loadScene("/nonexistent/dir/scene.yaml"); },
                {"/nonexistent/dir/scene.yaml", "cannot open scene file", "No such file"});
    expectError([] { loadScene(path("scenes")); }, {"scenes", "is a directory"});
}

TEST(SceneErrors, FileErrorsNameTheFile)
{
    const std::string file = path("tests/data/scenes/bad_dimensions.yaml");
    expectError([&] { loadScene(file); },
                {file + ": world.collision_objects[1].primitives[0].dimensions: cylinder expects 2 dimensions, got 3"});
}

TEST(SceneErrors, MalformedYaml)
{
    expectError([] { parseScene("world:\n  collision_objects: [a, b\n", "bad.yaml"); },
                {"bad.yaml: YAML parse error at line ", "column"});
    expectError([] { parseScene("world: {collision_objects: []}\n  - x: :\n", "bad2.yaml"); },
                {"bad2.yaml: YAML parse error at line 2"});
}

TEST(SceneErrors, MissingOrWrongStructure)
{
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"", {"s.yaml: world: missing"}},
        {"name: scene\n", {"s.yaml: world: missing"}},
        {"- 1\n- 2\n", {"s.yaml: top level: expected a map"}},
        {"world: 3\n", {"s.yaml: world: expected a map, got '3'"}},
        {"world: {}\n", {"s.yaml: world.collision_objects: missing"}},
        {"world:\n  collision_objects: {a: 1}\n", {"world.collision_objects: expected a sequence, got a map"}},
        {"world:\n  collision_objects: [3]\n", {"world.collision_objects[0]: expected a map, got '3'"}},
        {"wrld: {}\n", {"s.yaml: top level: unknown key 'wrld'"}},
        {"world:\n  collision_objects: []\n  octomap: {a: 1}\n", {"world.octomap: octomaps are not supported"}},
        {"world:\n  collision_objects: []\n  objects: []\n", {"s.yaml: world: unknown key 'objects'"}},
    };
    for (const auto &[text, parts] : cases)
    {
        SCOPED_TRACE(text);
        expectError([&] { parseScene(text, "s.yaml"); }, parts);
    }
}

TEST(SceneErrors, BadObjects)
{
    const std::string box = "[{type: box, dimensions: [0.1, 0.2, 0.3]}]";
    const std::string pose = "{position: [0, 0, 0], orientation: [0, 0, 0, 1]}";
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {document({object("A"), object("B"), object("A")}),
         {"world.collision_objects[2].id: duplicate id 'A' (first used by world.collision_objects[0])"}},
        {document({"{primitives: " + box + ", primitive_poses: [" + pose + "]}"}),
         {"world.collision_objects[0].id: missing"}},
        {document({object("[1, 2]")}), {"world.collision_objects[0].id: expected a string, got a sequence"}},
        {document({object("A", box, "[" + pose + "]", "", "{frame_id: world}")}),
         {"world.collision_objects[0].header.frame_id: unknown frame 'world' (only 'base_link'"}},
        {document({object("A", box, "[" + pose + "]", "", "{frame: base_link}")}),
         {"world.collision_objects[0].header: unknown key 'frame'"}},
        {document({object("A", box, "[" + pose + "]", "", "base_link")}),
         {"world.collision_objects[0].header: expected a map, got 'base_link'"}},
        {document({object("A", box, "[" + pose + "]", "id: B")}), {"world.collision_objects[0]: duplicate key 'id'"}},
        {document({object("A", box, "[" + pose + ", " + pose + "]")}),
         {"world.collision_objects[0].primitive_poses: expected 1 poses (one per primitive), got 2"}},
        {document({object("A", "[{type: sphere, dimensions: [0.1]}, {type: sphere, dimensions: [0.1]}]")}),
         {"world.collision_objects[0].primitive_poses: expected 2 poses (one per primitive), got 1"}},
        {document({object("A", "[]", "[]")}),
         {"world.collision_objects[0]: must contain at least one primitive, mesh or plane"}},
        {document({"{id: A, primitive_poses: [" + pose + "]}"}), {"world.collision_objects[0].primitives: missing"}},
        {document({"{id: A, primitives: " + box + "}"}), {"world.collision_objects[0].primitive_poses: missing"}},
        {document({object("A", box, "[" + pose + "]", "primitive_pose: []")}),
         {"world.collision_objects[0]: unknown key 'primitive_pose'"}},
        {document({object("A", box, "[" + pose + "]", "meshes: [{vertices: []}]")}),
         {"world.collision_objects[0].mesh_poses: missing"}},
        {document({object("A", box, "[" + pose + "]", "meshes: [{vertices: []}], mesh_poses: [" + pose + "]")}),
         {"world.collision_objects[0].meshes[0].triangles: missing"}},
        {document({object("A", box, "[" + pose + "]", "operation: 1")}),
         {"world.collision_objects[0].operation: only 'add'"}},
    };
    for (const auto &[text, parts] : cases)
    {
        SCOPED_TRACE(text);
        expectError([&] { parseScene(text, "o.yaml"); }, parts);
        expectError([&] { parseScene(text, "o.yaml"); }, {"o.yaml: "});
    }
    EXPECT_NO_THROW(parseScene(document({object("A", box, "[" + pose + "]", "operation: 0, meshes: []")})));
}

TEST(SceneErrors, BadPrimitives)
{
    const std::string p = "world.collision_objects[0].primitives[0]";
    const std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> cases = {
        {"torus", "[0.1, 0.2]", {p + ".type: unknown primitive type 'torus' (known: box, sphere, cylinder, cone, "
                                     "ellipsoid, capsule, truncated_cone)"}},
        {"cylinder", "[0.1, 0.2, 0.3]", {p + ".dimensions: cylinder expects 2 dimensions, got 3"}},
        {"box", "[0.1, 0.2]", {p + ".dimensions: box expects 3 dimensions, got 2"}},
        {"sphere", "[]", {p + ".dimensions: sphere expects 1 dimensions, got 0"}},
        {"box", "[0.1, 0, 0.3]", {p + ".dimensions: box dimension [1] must be a finite value > 0"}},
        {"cone", "[0.1, -0.2]", {p + ".dimensions: cone dimension [1] must be a finite value > 0"}},
        {"capsule", "[.nan, 0.2]", {p + ".dimensions: capsule dimension [0] must be a finite value > 0", "nan"}},
        {"sphere", "[.inf]", {p + ".dimensions: sphere dimension [0] must be a finite value > 0"}},
        {"ellipsoid", "[0.1, abc, 0.3]", {p + ".dimensions[1]: expected a number, got 'abc'"}},
        {"ellipsoid", "[0.1, [1], 0.3]", {p + ".dimensions[1]: expected a number, got a sequence"}},
        {"sphere", "0.1", {p + ".dimensions: expected a sequence of numbers, got '0.1'"}},
        {"truncated_cone", "[0.1, 0, 0.05]", {p + ".dimensions: truncated_cone dimension [1] must be"}},
    };
    for (const auto &[type, dims, parts] : cases)
    {
        SCOPED_TRACE(type + " " + dims);
        expectError([&] { parseScene(withPrimitive(type, dims), "p.yaml"); }, parts);
    }
    expectError([&] { parseScene(document({object("A", "[{dimensions: [0.1]}]")}), "p.yaml"); },
                {"p.yaml: " + p + ".type: missing"});
    expectError([&] { parseScene(document({object("A", "[{type: sphere}]")}), "p.yaml"); },
                {"p.yaml: " + p + ".dimensions: missing"});
    expectError([&] { parseScene(document({object("A", "[{type: sphere, dimensions: [1], radius: 2}]")}), "p.yaml"); },
                {"p.yaml: " + p + ": unknown key 'radius'"});
    // A truncated cone's top radius may be 0 (a cone).
    EXPECT_NO_THROW(parseScene(withPrimitive("truncated_cone", "[0.1, 0.05, 0]")));
}

TEST(SceneErrors, BadPoses)
{
    const std::string p = "world.collision_objects[0].primitive_poses[0]";
    const std::vector<std::tuple<std::string, std::string, std::vector<std::string>>> cases = {
        {"[0, 0, 0]", "[0, 0, 0, 1.7]",
         {p + ".orientation: non-unit quaternion, norm 1.7 (must be within 0.001 of 1)"}},
        {"[0, 0, 0]", "[0, 0, 0, 0]", {p + ".orientation: non-unit quaternion, norm 0"}},
        {"[0, 0, 0]", "[0, 0, 1]", {p + ".orientation: expected 4 values [x, y, z, w], got 3"}},
        {"[0, 0, 0]", "[0, 0, .nan, 1]", {p + ".orientation[2]: must be finite, got nan"}},
        {"[0, 0, 0]", "{x: 0, y: 0, z: 0}", {p + ".orientation.w: expected a number, got nothing"}},
        {"[0, 0]", "[0, 0, 0, 1]", {p + ".position: expected 3 values [x, y, z], got 2"}},
        {"[0, .inf, 0]", "[0, 0, 0, 1]", {p + ".position[1]: must be finite, got inf"}},
        {"[0, 0, x]", "[0, 0, 0, 1]", {p + ".position[2]: expected a number, got 'x'"}},
        {"{x: 0, y: 0, z: 0, q: 1}", "[0, 0, 0, 1]", {p + ".position: unknown key 'q'"}},
    };
    for (const auto &[position, orientation, parts] : cases)
    {
        SCOPED_TRACE(position + " " + orientation);
        expectError([&] { parseScene(withPose(position, orientation), "q.yaml"); }, parts);
    }
    const std::string box = "[{type: box, dimensions: [0.1, 0.2, 0.3]}]";
    expectError([&] { parseScene(document({object("A", box, "[{position: [0, 0, 0]}]")}), "q.yaml"); },
                {"q.yaml: " + p + ".orientation: missing"});
    expectError([&] { parseScene(document({object("A", box, "[3]")}), "q.yaml"); },
                {"q.yaml: " + p + ": expected a map, got '3'"});
    expectError(
        [&] {
            parseScene(document({object("A", box, "[{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]",
                                        "pose: {position: [0, 0, 0], orientation: [0, 0, 0, 2]}")}),
                       "q.yaml");
        },
        {"q.yaml: world.collision_objects[0].pose.orientation: non-unit quaternion, norm 2"});
}

TEST(SceneErrors, BadProblemBlock)
{
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"{target: Nope}", {"b.yaml: ompl_grasp.target: unknown object id 'Nope' (known: A, B)"}},
        {"{target: [A]}", {"b.yaml: ompl_grasp.target: expected a string, got a sequence"}},
        {"{start: [0, 0, 0, 0, 0]}", {"b.yaml: ompl_grasp.start: expected 6 to 7 values (one per arm joint), got 5"}},
        {"{start: [0, 0, 0, 0, 0, 0, 0, 0]}", {"b.yaml: ompl_grasp.start: expected 6 to 7 values", "got 8"}},
        {"{start: [0, 0, .nan, 0, 0, 0, 0]}", {"b.yaml: ompl_grasp.start[2]: must be finite, got nan"}},
        {"{start: [0, 0, a, 0, 0, 0, 0]}", {"b.yaml: ompl_grasp.start[2]: expected a number, got 'a'"}},
        {"{start: 0}", {"b.yaml: ompl_grasp.start: expected a sequence of numbers"}},
        {"{base_pose: [0, 0, 0]}", {"b.yaml: ompl_grasp.base_pose: expected 4 values [x, y, z, yaw], got 3"}},
        {"{base_pose: [0, 0, 0, 0, 0]}", {"b.yaml: ompl_grasp.base_pose: expected 4 values", "got 5"}},
        {"{base_pose: [0, 0, 0, -.inf]}", {"b.yaml: ompl_grasp.base_pose[3]: must be finite, got -inf"}},
        {"{hand_yaw: left}", {"b.yaml: ompl_grasp.hand_yaw: expected a number, got 'left'"}},
        {"{hand_yaw: .nan}", {"b.yaml: ompl_grasp.hand_yaw: must be finite"}},
        {"{targte: A}", {"b.yaml: ompl_grasp: unknown key 'targte' (allowed: base_pose, hand_yaw, target, start, robots, target_motion, conveyor)"}},
        {"[1, 2]", {"b.yaml: ompl_grasp: expected a map, got a sequence"}},
    };
    for (const auto &[block, parts] : cases)
    {
        SCOPED_TRACE(block);
        expectError([&] { parseScene(document({object("A"), object("B")}, block), "b.yaml"); }, parts);
    }
}

// ---------------------------------------------------------------------------------------------
// Moving target: ompl_grasp: target_motion: {linear_velocity: [vx, vy, vz]} (m/s, world frame)

TEST(SceneTargetMotion, ParsesLinearVelocityAndRoundTrips)
{
    const Scene s = parseScene(document({object("A")}, "{target: A, target_motion: {linear_velocity: [0, 0.1, 0]}}"),
                               "m.yaml");
    ASSERT_TRUE(s.targetVelocity.has_value());
    EXPECT_EQ(*s.targetVelocity, Eigen::Vector3d(0.0, 0.1, 0.0));
    const Scene again = parseScene(sceneToYaml(s), "again.yaml");
    ASSERT_TRUE(again.targetVelocity.has_value());
    EXPECT_EQ(*again.targetVelocity, *s.targetVelocity);
    // absent: a static target, and sceneToYaml writes no target_motion
    const Scene still = parseScene(document({object("A")}, "{target: A}"), "s.yaml");
    EXPECT_FALSE(still.targetVelocity.has_value());
    EXPECT_EQ(sceneToYaml(still).find("target_motion"), std::string::npos);
    // exactly the maximum speed is accepted
    const Scene fast = parseScene(document({object("A")}, "{target_motion: {linear_velocity: [2, 0, 0]}}"), "f.yaml");
    EXPECT_DOUBLE_EQ(fast.targetVelocity->norm(), kMaxTargetSpeed);
}

TEST(SceneTargetMotion, BadValuesNameTheField)
{
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"{target_motion: {linear_velocity: [0, .nan, 0]}}",
         {"b.yaml: ompl_grasp.target_motion.linear_velocity[1]", "must be finite"}},
        {"{target_motion: {linear_velocity: [.inf, 0, 0]}}",
         {"b.yaml: ompl_grasp.target_motion.linear_velocity[0]", "must be finite"}},
        {"{target_motion: {linear_velocity: [0, 2.5, 0]}}",
         {"b.yaml: ompl_grasp.target_motion.linear_velocity", "speed 2.5 m/s exceeds the maximum 2 m/s"}},
        {"{target_motion: {linear_velocity: [1.5, 1.5, 0]}}", {"ompl_grasp.target_motion.linear_velocity", "exceeds"}},
        {"{target_motion: {linear_velocity: [0, 0.1]}}",
         {"ompl_grasp.target_motion.linear_velocity", "expected 3 values"}},
        {"{target_motion: {linear_velocity: [0, fast, 0]}}", {"ompl_grasp.target_motion.linear_velocity"}},
        {"{target_motion: {}}", {"ompl_grasp.target_motion", "missing linear_velocity"}},
        {"{target_motion: {angular_velocity: [0, 0, 1]}}",
         {"ompl_grasp.target_motion: unknown key 'angular_velocity' (allowed: linear_velocity)"}},
        {"{target_motion: [0, 0.1, 0]}", {"ompl_grasp.target_motion"}},
    };
    for (const auto &c : cases)
    {
        SCOPED_TRACE(c.first);
        expectError([&] { parseScene(document({object("A")}, c.first), "b.yaml"); }, c.second);
    }
}

TEST(SceneTargetMotion, ValidateTargetVelocity)
{
    EXPECT_NO_THROW(validateTargetVelocity(Eigen::Vector3d(0.0, -0.2, 0.0), "ctx"));
    expectError([] { validateTargetVelocity(Eigen::Vector3d(0.0, std::nan(""), 0.0), "ctx"); },
                {"ctx: target velocity must be finite"});
    expectError([] { validateTargetVelocity(Eigen::Vector3d(0.0, 0.0, -3.0), "ctx"); },
                {"ctx: target speed 3 m/s exceeds the maximum 2 m/s"});
}

// ---------------------------------------------------------------------------------------------
// Conveyor (ompl_grasp_conveyor): ompl_grasp: conveyor: {belt: ID, direction: [dx, dy, dz], entry: [x, y, z]}

TEST(SceneConveyor, ParsesNormalisesAndRoundTrips)
{
    const Scene s = parseScene(
        document({object("belt")}, "{conveyor: {belt: belt, direction: [0, -2, 0], entry: [0.85, 0.55, 0.72]}}"),
        "c.yaml");
    ASSERT_TRUE(s.conveyor.has_value());
    EXPECT_EQ(s.conveyor->belt, "belt");
    EXPECT_EQ(s.conveyor->direction, Eigen::Vector3d(0.0, -1.0, 0.0));  // unit length
    EXPECT_EQ(s.conveyor->entry, Eigen::Vector3d(0.85, 0.55, 0.72));
    const Scene again = parseScene(sceneToYaml(s), "again.yaml");
    ASSERT_TRUE(again.conveyor.has_value());
    EXPECT_EQ(again.conveyor->belt, "belt");
    EXPECT_EQ(again.conveyor->direction, s.conveyor->direction);
    EXPECT_EQ(again.conveyor->entry, s.conveyor->entry);
    EXPECT_FALSE(parseScene(document({object("belt")}, "{}"), "n.yaml").conveyor.has_value());
}

TEST(SceneConveyor, BadValuesNameTheField)
{
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"{conveyor: {belt: nope, direction: [1, 0, 0], entry: [0, 0, 0]}}",
         {"b.yaml: ompl_grasp.conveyor.belt: unknown object id 'nope' (known: belt)"}},
        {"{conveyor: {belt: belt, direction: [0, 0, 0], entry: [0, 0, 0]}}",
         {"ompl_grasp.conveyor.direction", "must not be zero"}},
        {"{conveyor: {belt: belt, direction: [.nan, 0, 0], entry: [0, 0, 0]}}",
         {"ompl_grasp.conveyor.direction[0]", "must be finite"}},
        {"{conveyor: {belt: belt, direction: [1, 0, 0], entry: [0, 0]}}",
         {"ompl_grasp.conveyor.entry", "expected 3 values"}},
        {"{conveyor: {belt: belt, entry: [0, 0, 0]}}", {"ompl_grasp.conveyor", "missing direction"}},
        {"{conveyor: {belt: belt, direction: [1, 0, 0], entry: [0, 0, 0], speed: 1}}",
         {"ompl_grasp.conveyor: unknown key 'speed'"}},
        {"{conveyor: belt}", {"ompl_grasp.conveyor"}},
    };
    for (const auto &c : cases)
    {
        SCOPED_TRACE(c.first);
        expectError([&] { parseScene(document({object("belt")}, c.first), "b.yaml"); }, c.second);
    }
}
