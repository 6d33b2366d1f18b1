// Google Benchmark: FK, Jacobian, IK and isValid on the bundled table scene (not a test).
#include <benchmark/benchmark.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/Scene.h"

using namespace ompl_grasp;

namespace
{
    struct Fixture
    {
        Scene scene = loadScene(std::string(OMPL_GRASP_SOURCE_DIR) + "/scenes/motion_bench_maker/table.yaml");
        RobotModelPtr model;
        CollisionScenePtr collision;
        std::vector<ArmVector> qs;
        Fixture()
        {
            RobotModelOptions opt;
            opt.X_WB = scene.basePose->toIsometry();
            model = RobotModel::fromUrdfFile(std::string(OMPL_GRASP_SOURCE_DIR) + "/robots/wam7_bh280.urdf", opt);
            collision = std::make_shared<CollisionScene>(model, scene.objects);
            ompl::RNG rng(1);
            qs.resize(1024);
            for (auto &q : qs)
                for (int i = 0; i < kArmDof; ++i)
                    q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
        }
        static Fixture &get()
        {
            static Fixture f;
            return f;
        }
    };
}  // namespace

static void BM_ForwardKinematicsAllLinks(benchmark::State &st)
{
    auto &f = Fixture::get();
    RobotData data(*f.model);
    const Eigen::VectorXd hand = f.model->openHand();
    std::size_t k = 0;
    for (auto _ : st)
    {
        forwardKinematics(*f.model, data, f.qs[k++ & 1023], hand);
        benchmark::DoNotOptimize(data.X_WL.back());
    }
}
BENCHMARK(BM_ForwardKinematicsAllLinks);

static void BM_ArmForwardKinematics(benchmark::State &st)
{
    auto &f = Fixture::get();
    RobotData data(*f.model);
    std::size_t k = 0;
    for (auto _ : st)
    {
        armForwardKinematics(*f.model, data, f.qs[k++ & 1023]);
        benchmark::DoNotOptimize(data.X_WL[f.model->graspFrame()]);
    }
}
BENCHMARK(BM_ArmForwardKinematics);

static void BM_Jacobian(benchmark::State &st)
{
    auto &f = Fixture::get();
    RobotData data(*f.model);
    Jacobian6 J;
    std::size_t k = 0;
    for (auto _ : st)
    {
        armForwardKinematics(*f.model, data, f.qs[k++ & 1023]);
        computeFrameJacobian(*f.model, data, f.model->graspFrame(), J);
        benchmark::DoNotOptimize(J);
    }
}
BENCHMARK(BM_Jacobian);

/** The benchmark loop of the IK benchmarks: solves req for the 256 targets in turn; counter "success". */
static void runIk(benchmark::State &st, const RobotModel &model, RobotData &data, IkRequest &req,
                  const std::vector<Eigen::Isometry3d> &targets, ompl::RNG &rng)
{
    IkResult res;
    std::size_t k = 0;
    int ok = 0;
    for (auto _ : st)
    {
        req.X_WF = targets[k++ & 255];
        ok += solveIk(model, data, req, rng, res);
    }
    st.counters["success"] = static_cast<double>(ok) / static_cast<double>(st.iterations());
}

static void BM_IkSolveReachable(benchmark::State &st)
{
    auto &f = Fixture::get();
    RobotData data(*f.model);
    std::vector<Eigen::Isometry3d> targets;
    for (int k = 0; k < 256; ++k)
    {
        armForwardKinematics(*f.model, data, f.qs[k]);
        targets.push_back(data.X_WL[f.model->graspFrame()]);
    }
    ompl::RNG rng(2);
    IkRequest req;
    runIk(st, *f.model, data, req, targets, rng);
}
BENCHMARK(BM_IkSolveReachable);

/** The same reachable poses with the closed-form solver (IkRequest::analytic): Arg 0 unseeded (random q3
    values), Arg 1 seeded by the pose's own configuration moved by 0.05 rad per joint (the IK seed cache's case). */
static void BM_IkSolveReachableAnalytic(benchmark::State &st)
{
    auto &f = Fixture::get();
    RobotData data(*f.model);
    const AnalyticArmIk ik = computeAnalyticArmIk(*f.model);
    std::vector<Eigen::Isometry3d> targets;
    std::vector<ArmVector> seeds;
    for (int k = 0; k < 256; ++k)
    {
        armForwardKinematics(*f.model, data, f.qs[k]);
        targets.push_back(data.X_WL[f.model->graspFrame()]);
        seeds.push_back((f.qs[k].array() + 0.05).matrix().cwiseMin(f.model->armUpper()));
    }
    ompl::RNG rng(2);
    IkRequest req;
    req.analytic = &ik;
    IkResult res;
    std::size_t k = 0;
    int ok = 0;
    for (auto _ : st)
    {
        const std::size_t i = k++ & 255;
        req.X_WF = targets[i];
        req.seed = st.range(0) == 1 ? &seeds[i] : nullptr;
        ok += solveIk(*f.model, data, req, rng, res);
    }
    st.counters["success"] = static_cast<double>(ok) / static_cast<double>(st.iterations());
}
BENCHMARK(BM_IkSolveReachableAnalytic)->Arg(0)->Arg(1);

/** Poses the arm cannot take although their wrist centre is within reach (the reach prefilter passes them):
    random reachable poses turned by 120 deg about their approach axis plus a 0.3 m shift, both solvers, the
    grasp search's settings (4 restarts with abandoning / 16 q3 values). Arg 0 numeric, Arg 1 closed form. */
static void BM_IkSolveMostlyUnreachable(benchmark::State &st)
{
    auto &f = Fixture::get();
    RobotData data(*f.model);
    const AnalyticArmIk ik = computeAnalyticArmIk(*f.model);
    const ArmReach reach = computeArmReach(*f.model);
    std::vector<Eigen::Isometry3d> targets;
    for (int k = 0; k < 256; ++k)
    {
        armForwardKinematics(*f.model, data, f.qs[k]);
        Eigen::Isometry3d X = data.X_WL[f.model->graspFrame()];
        X.linear() = X.linear() * Eigen::AngleAxisd(2.0944, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        X.translation() += 0.3 * X.linear().col(0);
        targets.push_back(X);
    }
    ompl::RNG rng(2);
    IkRequest req;
    req.reach = &reach;
    req.maxAttempts = 4;
    req.abandonAfter = 20;
    req.analytic = st.range(0) == 1 ? &ik : nullptr;
    runIk(st, *f.model, data, req, targets, rng);
}
BENCHMARK(BM_IkSolveMostlyUnreachable)->Arg(0)->Arg(1);

static void BM_IsValidTableScene(benchmark::State &st)
{
    auto &f = Fixture::get();
    auto space = std::make_shared<ArmStateSpace>(f.model);
    auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    auto checker = std::make_shared<ArmValidityChecker>(si, f.collision);
    std::vector<ompl::base::State *> states;
    for (const auto &q : f.qs)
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
BENCHMARK(BM_IsValidTableScene);

BENCHMARK_MAIN();
