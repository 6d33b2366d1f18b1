/* ompl_grasp: Google Benchmark kernels for grasp quality (force-closure LPs, epsilon fast vs qhull, Harada).

   Each benchmark cycles through 64 fixed force-closure contact sets (contacts on a 5 cm sphere with normals
   towards the centre, mu in [0.3, 1], drawn from ompl::RNG with a fixed seed), so that warm caches of one set do
   not flatter the figures. Goals (one core): checkForceClosure <= 20 us, epsilonQuality (fast) <= 50 us.
   checkForceClosure (fast exact LP path) and checkForceClosureClp (the Clp reference path) run side by side on the
   same sets; "fallbacks" counts the LPs the fast path handed to Clp, "pivots/LP" its mean pivots per LP. */
#include <vector>

#include <benchmark/benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/validity/detail/grasp_quality_detail.h"
#include "ompl_grasp/validity/grasp_quality.h"

using namespace ompl_grasp;

namespace
{
    constexpr double kRadius = 0.05;

    /** 64 force-closure sets of \a count contacts (epsilon with 8 edges > 0). */
    const std::vector<std::vector<Contact>> &closureSets(int count)
    {
        static std::vector<std::vector<Contact>> cache[16];
        std::vector<std::vector<Contact>> &sets = cache[count];
        if (!sets.empty())
            return sets;
        ompl::RNG rng(1234 + count);
        while (sets.size() < 64)
        {
            std::vector<Contact> cs;
            for (int i = 0; i < count; ++i)
            {
                Eigen::Vector3d d(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
                d.normalize();
                Contact c;
                c.position = kRadius * d;
                c.normal = -d;
                c.mu = rng.uniformReal(0.3, 1.0);
                cs.push_back(c);
            }
            if (epsilonQualityQhull(cs, Eigen::Vector3d::Zero(), kRadius, 8) > 0.0)
                sets.push_back(cs);
        }
        return sets;
    }

    /** "fallbacks": LPs the fast path handed to Clp; "pivots/LP": mean simplex pivots of the fast solves. */
    void reportLpCounters(benchmark::State &state, GraspQualityWorkspace &ws)
    {
        state.counters["fallbacks"] = static_cast<double>(ws.forceClosureFallbackCount());
        const GraspQualityWorkspace::Impl &impl = ws.impl();
        if (impl.fastLpSolves > 0)
            state.counters["pivots/LP"] =
                static_cast<double>(impl.fastLpPivots) / static_cast<double>(impl.fastLpSolves);
    }

    using ForceClosureFunction = ForceClosureResult (*)(const std::vector<Contact> &, const ForceClosureOptions &,
                                                        GraspQualityWorkspace &);

    void forceClosure(benchmark::State &state, ContactModel model, ForceClosureFunction check)
    {
        const auto &sets = closureSets(static_cast<int>(state.range(0)));
        ForceClosureOptions options;
        options.model = model;
        GraspQualityWorkspace ws;
        std::size_t i = 0;
        for (auto _ : state)
        {
            const ForceClosureResult r = check(sets[i++ % sets.size()], options, ws);
            benchmark::DoNotOptimize(r.formClosureMargin);
        }
        reportLpCounters(state, ws);
    }

    void handJacobian(benchmark::State &state, ForceClosureFunction check)
    {
        const auto &sets = closureSets(static_cast<int>(state.range(0)));
        // J = I: fully actuated contacts (LP3 has only lambda = 0 left); J = 0 (one locked joint): LP3 is the full
        // internal-force LP over N(G)
        const Eigen::Index m = 4 * state.range(0);
        const Eigen::MatrixXd jacobian =
            state.range(1) == 0 ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(m, m)) : Eigen::MatrixXd::Zero(m, 1);
        ForceClosureOptions options;
        options.handJacobian = &jacobian;
        GraspQualityWorkspace ws;
        std::size_t i = 0;
        for (auto _ : state)
        {
            const ForceClosureResult r = check(sets[i++ % sets.size()], options, ws);
            benchmark::DoNotOptimize(r.internalForceMargin);
        }
        reportLpCounters(state, ws);
    }

    ForceClosureResult fastPath(const std::vector<Contact> &cs, const ForceClosureOptions &o, GraspQualityWorkspace &ws)
    {
        return checkForceClosure(cs, o, ws);
    }

    ForceClosureResult clpPath(const std::vector<Contact> &cs, const ForceClosureOptions &o, GraspQualityWorkspace &ws)
    {
        return checkForceClosureClp(cs, o, ws);
    }

    void BM_CheckForceClosureSoftFinger(benchmark::State &state)
    {
        forceClosure(state, ContactModel::SoftFinger, fastPath);
    }

    void BM_CheckForceClosureSoftFingerClp(benchmark::State &state)
    {
        forceClosure(state, ContactModel::SoftFinger, clpPath);
    }

    void BM_CheckForceClosurePointContact(benchmark::State &state)
    {
        forceClosure(state, ContactModel::PointWithFriction, fastPath);
    }

    void BM_CheckForceClosurePointContactClp(benchmark::State &state)
    {
        forceClosure(state, ContactModel::PointWithFriction, clpPath);
    }

    void BM_CheckForceClosureWithHandJacobian(benchmark::State &state)
    {
        handJacobian(state, fastPath);
    }

    void BM_CheckForceClosureWithHandJacobianClp(benchmark::State &state)
    {
        handJacobian(state, clpPath);
    }

    void BM_EpsilonFast(benchmark::State &state)
    {
        const auto &sets = closureSets(static_cast<int>(state.range(0)));
        const int edges = static_cast<int>(state.range(1));
        GraspQualityWorkspace ws;
        std::size_t i = 0;
        for (auto _ : state)
            benchmark::DoNotOptimize(
                epsilonQuality(sets[i++ % sets.size()], Eigen::Vector3d::Zero(), kRadius, edges, ws));
        state.counters["fallbacks"] = static_cast<double>(ws.epsilonFallbackCount());
    }

    void BM_EpsilonQhull(benchmark::State &state)
    {
        const auto &sets = closureSets(static_cast<int>(state.range(0)));
        const int edges = static_cast<int>(state.range(1));
        std::size_t i = 0;
        for (auto _ : state)
            benchmark::DoNotOptimize(
                epsilonQualityQhull(sets[i++ % sets.size()], Eigen::Vector3d::Zero(), kRadius, edges));
    }

    void BM_Harada(benchmark::State &state)
    {
        const auto &sets = closureSets(static_cast<int>(state.range(0)));
        GraspQualityWorkspace ws;
        std::size_t i = 0;
        for (auto _ : state)
            benchmark::DoNotOptimize(haradaQuality(sets[i++ % sets.size()], Eigen::Vector3d::Zero(), kRadius, ws));
    }
}  // namespace

BENCHMARK(BM_CheckForceClosureSoftFinger)->Arg(3)->Arg(4)->Arg(6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckForceClosureSoftFingerClp)->Arg(3)->Arg(4)->Arg(6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckForceClosurePointContact)->Arg(3)->Arg(4)->Arg(6)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckForceClosurePointContactClp)->Arg(3)->Arg(4)->Arg(6)->Unit(benchmark::kMicrosecond);
// Args: contacts, Jacobian (0: J = I, 1: J = 0 with one column)
BENCHMARK(BM_CheckForceClosureWithHandJacobian)->Args({4, 0})->Args({4, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CheckForceClosureWithHandJacobianClp)->Args({4, 0})->Args({4, 1})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonFast)->Args({3, 8})->Args({4, 8})->Args({6, 8})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EpsilonQhull)->Args({3, 8})->Args({4, 8})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Harada)->Arg(3)->Arg(4)->Arg(6)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
