/* Google Benchmark: primitive queries (closest point, signed distance, surface sampling) and approach sampling. */
#include <vector>

#include <benchmark/benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/ApproachRules.h"
#include "ompl_grasp/goals/Primitive.h"

using namespace ompl_grasp;

namespace
{
    PrimitivePtr shape(int index)
    {
        switch (index)
        {
            case 0:
                return std::make_shared<SpherePrimitive>(0.04);
            case 1:
                return std::make_shared<EllipsoidPrimitive>(0.06, 0.04, 0.03);
            case 2:
                return std::make_shared<BoxPrimitive>(0.07, 0.05, 0.12);
            case 3:
                return std::make_shared<CylinderPrimitive>(0.12, 0.03);
            case 4:
                return std::make_shared<CapsulePrimitive>(0.1, 0.03);
            case 5:
                return std::make_shared<ConePrimitive>(0.1, 0.04);
            default:
                return std::make_shared<TruncatedConePrimitive>(0.1, 0.04, 0.02);
        }
    }

    /* 1024 query points in a cube of 1.5 bounding radii (inside and outside). */
    std::vector<Eigen::Vector3d> queries(const Primitive &p)
    {
        ompl::RNG rng(1);
        const double r = 1.5 * p.boundingRadius();
        std::vector<Eigen::Vector3d> q(1024);
        for (auto &x : q)
            x = Eigen::Vector3d(rng.uniformReal(-r, r), rng.uniformReal(-r, r), rng.uniformReal(-r, r));
        return q;
    }

    void BM_ClosestSurfacePoint(benchmark::State &state)
    {
        const auto p = shape(static_cast<int>(state.range(0)));
        const auto q = queries(*p);
        std::size_t i = 0;
        Eigen::Vector3d n;
        for (auto _ : state)
        {
            benchmark::DoNotOptimize(p->closestSurfacePoint(q[i++ & 1023], &n));
            benchmark::DoNotOptimize(n);
        }
        state.SetLabel(p->describe());
    }

    void BM_SignedDistance(benchmark::State &state)
    {
        const auto p = shape(static_cast<int>(state.range(0)));
        const auto q = queries(*p);
        std::size_t i = 0;
        for (auto _ : state)
            benchmark::DoNotOptimize(p->signedDistance(q[i++ & 1023]));
        state.SetLabel(p->describe());
    }

    void BM_SampleSurface(benchmark::State &state)
    {
        const auto p = shape(static_cast<int>(state.range(0)));
        ompl::RNG rng(2);
        Eigen::Vector3d n;
        for (auto _ : state)
        {
            benchmark::DoNotOptimize(p->sampleSurface(rng, &n));
            benchmark::DoNotOptimize(n);
        }
        state.SetLabel(p->describe());
    }

    void BM_ApproachSample(benchmark::State &state)
    {
        const ApproachRules rules(shape(static_cast<int>(state.range(0))));
        ompl::RNG rng(3);
        for (auto _ : state)
            benchmark::DoNotOptimize(rules.sample(rng));
        state.SetLabel(rules.primitive()->describe());
    }

    BENCHMARK(BM_ClosestSurfacePoint)->DenseRange(0, 6);
    BENCHMARK(BM_SignedDistance)->DenseRange(0, 6);
    BENCHMARK(BM_SampleSurface)->DenseRange(0, 6);
    BENCHMARK(BM_ApproachSample)->DenseRange(0, 6);
}  // namespace

BENCHMARK_MAIN();
