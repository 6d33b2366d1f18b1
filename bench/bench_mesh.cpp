// Google Benchmark: ArmValidityChecker::isValid on the table scene with a 50 k-triangle mesh obstacle, against the
// same scene without it and with a box of the mesh's extent in its place (issue 14; not a test).
#include <cmath>

#include <benchmark/benchmark.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/Scene.h"

using namespace ompl_grasp;

namespace
{
    constexpr int kCellsX = 125, kCellsY = 200;  // 2 x 125 x 200 = 50 000 triangles
    constexpr double kSizeX = 1.0, kSizeY = 1.6;  // m
    constexpr double kBump = 0.02;                // m, bump amplitude

    /** A bumpy plate: a height field z = kBump (1 + sin(2 pi x / 0.1) sin(2 pi y / 0.1)) / 2 over kSizeX x kSizeY
        (m), centred at the origin, two triangles per cell (an open surface, as scanned terrain is). */
    TriangleMesh bumpyPlate()
    {
        TriangleMesh m;
        for (int j = 0; j <= kCellsY; ++j)
            for (int i = 0; i <= kCellsX; ++i)
            {
                const double x = kSizeX * (static_cast<double>(i) / kCellsX - 0.5);
                const double y = kSizeY * (static_cast<double>(j) / kCellsY - 0.5);
                m.vertices.emplace_back(x, y, kBump * (1 + std::sin(2 * M_PI * x / 0.1) * std::sin(2 * M_PI * y / 0.1)) / 2);
            }
        auto id = [](int i, int j) { return j * (kCellsX + 1) + i; };
        for (int j = 0; j < kCellsY; ++j)
            for (int i = 0; i < kCellsX; ++i)
            {
                m.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
                m.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
            }
        return m;
    }

    struct Fixture
    {
        Scene scene = loadScene(std::string(OMPL_GRASP_SOURCE_DIR) + "/scenes/motion_bench_maker/table.yaml");
        RobotModelPtr model;
        CollisionScenePtr plain, withMesh, withBox;
        std::vector<ArmVector> qs, near;
        Fixture()
        {
            RobotModelOptions opt;
            opt.X_WB = scene.basePose->toIsometry();
            model = RobotModel::fromUrdfFile(std::string(OMPL_GRASP_SOURCE_DIR) + "/robots/wam7_bh280.urdf", opt);
            plain = std::make_shared<CollisionScene>(model, scene.objects);
            // the plate lies on the table top (z 0.72), over the part of it the arm reaches
            const Eigen::Isometry3d X_WM(Eigen::Translation3d(1.0, 0.0, 0.721));
            std::vector<SceneObject> objects = scene.objects;
            SceneObject plate;
            plate.id = "BumpyPlate";
            plate.meshes.push_back({std::make_shared<const TriangleMesh>(cleanMesh(bumpyPlate(), "bumpy plate")),
                                    X_WM, "", Eigen::Vector3d::Ones()});
            objects.push_back(plate);
            withMesh = std::make_shared<CollisionScene>(model, objects, CollisionSceneOptions{});
            objects.back().meshes.clear();
            objects.back().primitives.push_back(
                {ShapeSpec{ShapeType::Box, {kSizeX, kSizeY, kBump}},
                 Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.721 + kBump / 2))});
            withBox = std::make_shared<CollisionScene>(model, objects, CollisionSceneOptions{});
            ompl::RNG rng(1);
            qs.resize(1024);
            for (auto &q : qs)
                for (int i = 0; i < kArmDof; ++i)
                    q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
            // states whose robot comes within 5 cm of the plate (by the box of its extent, alone in a scene)
            CollisionSceneOptions o;
            o.selfCollisionSamples = 0;
            const CollisionScene plateOnly(model, {objects.back()}, o);
            CollisionData cd(plateOnly);
            const Eigen::VectorXd hand = model->openHand();
            while (near.size() < 1024)
            {
                ArmVector q;
                for (int i = 0; i < kArmDof; ++i)
                    q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
                if (obstacleClearance(plateOnly, cd, q, hand) < 0.05)
                    near.push_back(q);
            }
        }
        static Fixture &get()
        {
            static Fixture f;
            return f;
        }
    };
}  // namespace

/** Arg 0: the table scene; 1: plus the 50 k-triangle plate; 2: plus a box of the plate's extent instead; uniform
    random states. Args 3, 4, 5: the same three scenes, states whose robot comes within 5 cm of the plate (or its
    box; touching it included). */
static void BM_IsValidMeshObstacle(benchmark::State &st)
{
    auto &f = Fixture::get();
    const CollisionScenePtr scenes[3] = {f.plain, f.withMesh, f.withBox};
    auto space = std::make_shared<ArmStateSpace>(f.model);
    auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    auto checker = std::make_shared<ArmValidityChecker>(si, scenes[st.range(0) % 3]);
    std::vector<ompl::base::State *> states;
    for (const auto &q : st.range(0) < 3 ? f.qs : f.near)
    {
        states.push_back(space->allocState());
        ArmStateSpace::copyFromArm(q, states.back());
    }
    std::size_t k = 0;
    int valid = 0;
    for (auto _ : st)
        valid += checker->isValid(states[k++ & 1023]);
    st.counters["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(st.iterations());
    st.counters["checks_per_s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
    for (auto *s : states)
        space->freeState(s);
}
BENCHMARK(BM_IsValidMeshObstacle)->DenseRange(0, 5);

/** Building the collision scene with the plate (its BVH: once per scene). */
static void BM_BuildSceneWithMesh(benchmark::State &st)
{
    auto &f = Fixture::get();
    std::vector<SceneObject> objects = f.scene.objects;
    SceneObject plate;
    plate.id = "BumpyPlate";
    plate.meshes.push_back({std::make_shared<const TriangleMesh>(cleanMesh(bumpyPlate(), "bumpy plate")),
                            Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.721)), "", Eigen::Vector3d::Ones()});
    objects.push_back(plate);
    CollisionSceneOptions o;
    o.selfCollisionSamples = 0;
    for (auto _ : st)
        benchmark::DoNotOptimize(CollisionScene(f.model, objects, o).objectGeometries().size());
}
BENCHMARK(BM_BuildSceneWithMesh)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
