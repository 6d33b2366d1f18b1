/* ompl_grasp: the transfer's timing compared (a program, not a test; issue 16, "Time-optimal execution").

   For every (scene, run) BiGraspRRT plans once, and tools::computeExecution builds the execution three times:
   the transfer with a stop at every corner (rest), with parabolic corner blends (blend) and with the blended
   curve retimed time-optimally (optimal, TOPP-RA); plan + post-processing + execution of each is recorded
   against the seed's 5 s. Their shortcut paths can differ (OMPL's PathSimplifier draws from the global RNG), so
   the durations are compared on one polyline, the blend execution's transfer: it is timed the three ways with
   TrajectoryBuilder (blends checked as computeExecution checks them), and each transfer is compared with the
   brute-force dynamic-programming reference of the tests (tests/ompl_plugins/dp_reference.h, a relaxation: a
   lower bound up to its midpoint rule) on its own curve and the same limits.

   Usage: transfer_timing [--runs N] [--seed S] [--scenes a,b,...] [--time S]
   Scene names as in dense_check (table, box, bookshelf_small, shape_*, confined_*; default: all). OMPL's RNG is
   seeded once (--seed, default 1); runs continue the stream. Prints a Markdown table. */

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/TimeOptimal.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "tools/PlanRunner.h"

#include "../tests/ompl_plugins/dp_reference.h"
#include "bench_util.h"

namespace
{
    using namespace ompl_grasp;
    using namespace ompl_grasp::tools;

    std::string scenePath(const std::string &name)
    {
        const std::filesystem::path root(OMPL_GRASP_SOURCE_DIR);
        for (const auto &p : {root / "scenes" / (name + ".yaml"), root / "scenes" / "motion_bench_maker" / (name + ".yaml")})
            if (std::filesystem::exists(p))
                return p.string();
        throwError("unknown scene '", name, "'");
    }

    std::vector<std::string> allScenes()
    {
        std::vector<std::string> out = {"table", "box", "bookshelf_small"};
        std::vector<std::string> own;
        for (const auto &e : std::filesystem::directory_iterator(std::filesystem::path(OMPL_GRASP_SOURCE_DIR) / "scenes"))
        {
            const std::string stem = e.path().stem().string();
            if (e.path().extension() == ".yaml" && (stem.rfind("shape_", 0) == 0 || stem.rfind("confined_", 0) == 0))
                own.push_back(stem);
        }
        std::sort(own.begin(), own.end());
        out.insert(out.end(), own.begin(), own.end());
        return out;
    }

    double median(std::vector<double> v)
    {
        if (v.empty())
            return 0.0;
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    }

    double maximum(const std::vector<double> &v)
    {
        return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    }

    struct Timing
    {
        const char *name;
        bool blend, optimal;
        std::vector<double> transfer, dpRatio, total;
        int stoppedCorners = 0, corners = 0, under5 = 0;
    };
}  // namespace

int main(int argc, char **argv)
{
    int runs = 10;
    unsigned int seed = 1;
    double timeLimit = 5.0;
    std::vector<std::string> scenes;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        if (i + 1 >= argc)
        {
            std::cerr << "missing value after " << a << "\n";
            return 2;
        }
        const std::string v = argv[++i];
        if (a == "--runs")
            runs = std::atoi(v.c_str());
        else if (a == "--seed")
            seed = static_cast<unsigned>(std::atoi(v.c_str()));
        else if (a == "--time")
            timeLimit = std::atof(v.c_str());
        else if (a == "--scenes")
            scenes = ompl_grasp_bench::splitList(v);
        else
        {
            std::cerr << "unknown option " << a << "\n";
            return 2;
        }
    }
    if (runs < 1 || seed < 1 || !(timeLimit > 0.0))
    {
        std::cerr << "--runs, --seed >= 1 and --time > 0 expected\n";
        return 2;
    }
    if (scenes.empty())
        scenes = allScenes();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    const std::string robot = std::string(OMPL_GRASP_SOURCE_DIR) + "/robots/wam7_bh280.urdf";

    std::cout << "| scene | runs | transfer rest / blend / optimal (median, s) | optimal / blend median, min | "
                 "transfer / DP reference max: rest, blend, optimal | plan + execution max: rest, blend, optimal "
                 "(s) | < 5 s: rest, blend, optimal | corners stopped: blend, optimal |\n|---|---|---|---|---|---|---|---|\n";
    try
    {
        for (const std::string &sceneName : scenes)
        {
            Timing timings[3] = {{"rest", false, false, {}, {}, {}}, {"blend", true, false, {}, {}, {}},
                                 {"optimal", true, true, {}, {}, {}}};
            std::vector<double> gain;
            int solved = 0;
            for (int r = 0; r < runs; ++r)
            {
                PlanOptions o;
                o.robot = robot;
                o.scene = scenePath(sceneName);
                o.timeLimit = timeLimit;
                GraspProblem problem(makeProblemConfig(o));
                problem.requireStartState();
                auto &ss = problem.simpleSetup();
                ss.setPlanner(makePlanner("BiGraspRRT", problem.spaceInformation()));
                const auto t0 = std::chrono::steady_clock::now();
                ss.solve(timeLimit);
                const double planTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                const GraspResult grasp = problem.graspResult();
                if (!ss.haveExactSolutionPath() || !grasp.valid)
                    continue;
                ++solved;
                TrajectoryLimits limits;  // those of computeExecution()
                limits.maxVelocity = problem.robotModel()->armVelocity();
                limits.maxAcceleration = wamDefaultAcceleration();
                const RobotModel &model = *problem.robotModel();
                const CollisionScene &scene = *problem.collisionScene();
                const Eigen::VectorXd &travelHand = problem.validityChecker()->handConfiguration();
                CollisionData data(scene);
                std::vector<ArmVector> polyline;  // the transfer of the blend execution (start ... pre-grasp)
                double blendTransfer = 0.0;
                for (Timing &t : timings)
                {
                    // the whole execution as the tools build it (its path can differ between the three: the
                    // PathSimplifier draws from OMPL's global RNG), for plan + post-processing + execution
                    ExecutionOptions e;
                    e.certify = CertifyMode::Off;
                    e.blendCorners = t.blend;
                    e.timeOptimal = t.optimal;
                    const Execution ex = computeExecution(problem, grasp, e);
                    if (!ex.ok)
                        throwError(sceneName, " run ", r, ": no execution (", ex.reason, ")");
                    const double total = planTime + ex.seconds + ex.trajectory.duration;
                    t.total.push_back(total);
                    t.under5 += total < 5.0;
                    if (t.blend && !t.optimal)
                        polyline.assign(ex.path.begin(), ex.path.end() - 1);
                }
                for (Timing &t : timings)
                {
                    // paired: the three timings of the same transfer polyline, blends checked as computeExecution
                    // checks them (arm limits, collisions with the travel hand)
                    CornerBlending blending;
                    blending.enabled = t.blend;
                    blending.timeOptimal = t.optimal;
                    if (t.blend)
                        blending.isValid = [&](const ArmVector &q) {
                            return model.withinArmLimits(q) && !inCollision(scene, data, q, travelHand);
                        };
                    TrajectoryBuilder builder(limits);
                    builder.addArmPath(polyline, travelHand, "transfer", blending);
                    const Trajectory traj = builder.build();
                    const TrajectoryPhase &transfer = traj.phases.front();
                    const double T = transfer.end - transfer.start;
                    t.transfer.push_back(T);
                    t.stoppedCorners += transfer.stoppedCorners;
                    t.corners += transfer.blendedCorners + transfer.stoppedCorners;
                    if (T > 0.0)
                    {
                        const double dp = ompl_grasp_test::dynamicProgrammingOptimum(
                            PathGeometry::fromTrajectoryPieces(traj.pieces), limits, 200, 2000);
                        t.dpRatio.push_back(T / dp);
                    }
                    if (t.blend && !t.optimal)
                        blendTransfer = T;
                    if (t.optimal && blendTransfer > 0.0)
                        gain.push_back(T / blendTransfer);
                }
            }
            std::cout << std::fixed << std::setprecision(3) << "| " << sceneName << " | " << solved << "/" << runs
                      << " | " << median(timings[0].transfer) << " / " << median(timings[1].transfer) << " / "
                      << median(timings[2].transfer) << " | " << std::setprecision(4) << median(gain) << ", "
                      << (gain.empty() ? 0.0 : *std::min_element(gain.begin(), gain.end())) << " | "
                      << maximum(timings[0].dpRatio) << ", " << maximum(timings[1].dpRatio) << ", "
                      << maximum(timings[2].dpRatio) << " | " << std::setprecision(2) << maximum(timings[0].total)
                      << ", " << maximum(timings[1].total) << ", " << maximum(timings[2].total) << " | "
                      << timings[0].under5 << ", " << timings[1].under5 << ", " << timings[2].under5 << " of "
                      << solved << " | " << timings[1].stoppedCorners << "/"
                      << timings[1].corners << ", " << timings[2].stoppedCorners << "/" << timings[2].corners
                      << " |" << std::endl;
        }
    }
    catch (const std::exception &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
