// Google Benchmark: hand closing, grasp evaluation and goal sampling per primitive, time to the first grasp per
// bundled scene (not a test).
#include <cstdlib>
#include <iostream>

#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"

using namespace ompl_grasp;

namespace
{
    const char *kShapes[] = {"sphere", "ellipsoid", "box", "cylinder", "capsule", "cone", "truncated_cone"};

    /** The problem of scenes/<scene>.yaml (built once). */
    GraspProblem &problemForScene(const std::string &scene)
    {
        static std::map<std::string, std::unique_ptr<GraspProblem>> cache;
        auto &p = cache[scene];
        if (!p)
        {
            ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
            GraspProblem::Config cfg;
            // OMPL_GRASP_BENCH_ROBOT: another robot's URDF (e.g. robots/panda.urdf, placed by the scene's entry)
            const char *robot = std::getenv("OMPL_GRASP_BENCH_ROBOT");
            cfg.robot = std::string(OMPL_GRASP_SOURCE_DIR) + "/" + (robot ? robot : "robots/wam7_bh280.urdf");
            cfg.scene = std::string(OMPL_GRASP_SOURCE_DIR) + "/scenes/" + scene + ".yaml";
            try
            {
                p = std::make_unique<GraspProblem>(cfg);
            }
            catch (const Error &e)
            {
                std::cerr << "bench_grasp: " << e.what() << " (robot from OMPL_GRASP_BENCH_ROBOT, relative to "
                          << OMPL_GRASP_SOURCE_DIR << ")\n";
                std::exit(2);
            }
        }
        return *p;
    }

    GraspProblem &problemFor(const std::string &shape)
    {
        return problemForScene("shape_" + shape);
    }

    /** A found grasp of the shape (searched once). */
    const Grasp &graspFor(const std::string &shape)
    {
        static std::map<std::string, Grasp> cache;
        auto it = cache.find(shape);
        if (it != cache.end())
            return it->second;
        Grasp g;
        GraspProblem &p = problemFor(shape);
        while (!p.goalRegion()->findGrasp(g))
        {
        }
        return cache[shape] = g;
    }
}  // namespace

static void BM_HandClose(benchmark::State &st)
{
    const std::string shape = kShapes[st.range(0)];
    GraspProblem &p = problemFor(shape);
    const Grasp &g = graspFor(shape);
    const HandModel &hand = p.goalRegion()->graspChecker().hand();
    HandCloseData data(*p.collisionScene());
    HandCloseResult res;
    HandCloseOptions opt;
    for (auto _ : st)
        hand.close(g.q, g.spread, opt, data, res);
    st.counters["contacts"] = static_cast<double>(res.contacts.size());
    st.counters["steps"] = res.steps;
    st.SetLabel(shape);
}
BENCHMARK(BM_HandClose)->DenseRange(0, 6)->Unit(benchmark::kMicrosecond);

static void BM_GraspEvaluate(benchmark::State &st)
{
    const std::string shape = kShapes[st.range(0)];
    GraspProblem &p = problemFor(shape);
    const Grasp &g = graspFor(shape);
    GraspEvaluation ev;
    for (auto _ : st)
        p.goalRegion()->graspChecker().evaluate(g.q, g.spread, ev);
    st.counters["close_us"] = ev.closeSeconds * 1e6;
    st.counters["score_us"] = ev.scoreSeconds * 1e6;
    st.SetLabel(shape);
}
BENCHMARK(BM_GraspEvaluate)->DenseRange(0, 6)->Unit(benchmark::kMicrosecond);

/** Time per valid goal and attempt success rate of GraspGoalRegion::findGrasp per primitive. */
static void BM_SampleGoal(benchmark::State &st)
{
    const std::string shape = kShapes[st.range(0)];
    GraspProblem &p = problemFor(shape);
    auto goal = p.goalRegion();
    goal->clear();
    Grasp g;
    long found = 0;
    for (auto _ : st)
        found += goal->findGrasp(g);
    const GraspGoalStatistics s = goal->statistics();
    st.counters["attempt_success"] = s.attempts ? static_cast<double>(s.found) / s.attempts : 0.0;
    st.counters["ms_per_goal"] = s.found ? 1e3 * s.timeTotal / s.found : 0.0;
    st.counters["calls_found"] = static_cast<double>(found) / st.iterations();
    st.SetLabel(shape);
}
BENCHMARK(BM_SampleGoal)->DenseRange(0, 6)->Unit(benchmark::kMillisecond);

namespace
{
    const char *kScenes[] = {"motion_bench_maker/table", "motion_bench_maker/box", "motion_bench_maker/bookshelf_small",
                             "shape_sphere",             "shape_ellipsoid",        "shape_box",
                             "shape_cylinder",           "shape_capsule",          "shape_cone",
                             "shape_truncated_cone"};
}  // namespace

/** Time to the first grasp on each bundled scene (what a planner's first goal root costs): every iteration
    clears the region (statistics, fallbacks) and searches until one grasp is found. */
static void BM_FirstGrasp(benchmark::State &st)
{
    const std::string scene = kScenes[st.range(0)];
    GraspProblem &p = problemForScene(scene);
    auto goal = p.goalRegion();
    Grasp g;
    long attempts = 0, pinches = 0, misses = 0;
    GraspGoalStatistics sum;  // where the attempts end, and the time in IK and scoring
    for (auto _ : st)
    {
        goal->clear();
        // an exhausted region (maxFailedAttempts without a grasp) returns false at once: counted as a miss
        while (!goal->findGrasp(g) && goal->couldSample())
        {
        }
        misses += goal->graspCount() == 0 ? 1 : 0;
        const GraspGoalStatistics s = goal->statistics();
        attempts += s.attempts;
        sum.noCandidate += s.noCandidate;
        sum.handBlocked += s.handBlocked;
        sum.ikFailed += s.ikFailed;
        sum.armInCollision += s.armInCollision;
        sum.graspRejected += s.graspRejected;
        sum.preGraspFailed += s.preGraspFailed;
        sum.liftFailed += s.liftFailed;
        sum.timeIk += s.timeIk;
        sum.timeScoring += s.timeScoring;
        sum.timeTotal += s.timeTotal;
        pinches += g.contacts.size() < 4u ? 1 : 0;
    }
    const double n = static_cast<double>(st.iterations());
    st.counters["attempts"] = static_cast<double>(attempts) / n;
    st.counters["pinch_share"] = static_cast<double>(pinches) / n;
    st.counters["miss_share"] = static_cast<double>(misses) / n;
    // per grasp: attempts ending at each stage, and ms spent in IK / scoring / the whole search
    st.counters["blocked"] = static_cast<double>(sum.handBlocked + sum.noCandidate) / n;
    st.counters["ik_fail"] = static_cast<double>(sum.ikFailed) / n;
    st.counters["arm_coll"] = static_cast<double>(sum.armInCollision) / n;
    st.counters["rejected"] = static_cast<double>(sum.graspRejected) / n;
    st.counters["pre_fail"] = static_cast<double>(sum.preGraspFailed) / n;
    st.counters["lift_fail"] = static_cast<double>(sum.liftFailed) / n;
    st.counters["ik_ms"] = 1e3 * sum.timeIk / n;
    st.counters["score_ms"] = 1e3 * sum.timeScoring / n;
    st.counters["total_ms"] = 1e3 * sum.timeTotal / n;
    st.SetLabel(scene);
}
BENCHMARK(BM_FirstGrasp)->DenseRange(0, 9)->Unit(benchmark::kMillisecond)->MinTime(2.0);

BENCHMARK_MAIN();
