/* Object abstraction: time for a 100k-triangle mesh and a 20k-point cloud, and the category recognition rate on
   generated noisy primitives (printed before the timings). Goals (issue 14): <= 100 ms, <= 50 ms, >= 95 %. */
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>

#include <benchmark/benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/ObjectAbstraction.h"
#include "../tests/goals/abstraction_cases.h"

using namespace ompl_grasp;

namespace
{
    const ShapeType kTypes[] = {ShapeType::Sphere,   ShapeType::Ellipsoid, ShapeType::Box,
                                ShapeType::Cylinder, ShapeType::Capsule,   ShapeType::Cone,
                                ShapeType::TruncatedCone};

    void BM_AbstractMesh100k(benchmark::State &state)
    {
        // 100 200 triangles: 501 rings x 100 segments
        const TriangleMesh mesh = ompl_grasp_test::cylinderMesh(0.12, 0.035, 100, 500);
        const ObjectAbstractor abstractor;
        std::size_t parts = 0;
        for (auto _ : state)
        {
            const Abstraction a = abstractor.abstract(mesh);
            parts = a.parts.size();
            benchmark::DoNotOptimize(a.parts.data());
        }
        state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
        state.counters["parts"] = static_cast<double>(parts);
    }
    BENCHMARK(BM_AbstractMesh100k)->Unit(benchmark::kMillisecond);

    void BM_AbstractMugMesh100k(benchmark::State &state)
    {
        // body 2 x 80 x 501 = 80 160 triangles, handle 2 x 200 x 50 = 20 000: 100 160 triangles, non-convex
        const TriangleMesh mesh = ompl_grasp_test::mugMesh(80, 500, 200, 50);
        const ObjectAbstractor abstractor;
        std::size_t parts = 0;
        for (auto _ : state)
        {
            const Abstraction a = abstractor.abstract(mesh);
            parts = a.parts.size();
            benchmark::DoNotOptimize(a.parts.data());
        }
        state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
        state.counters["parts"] = static_cast<double>(parts);
    }
    BENCHMARK(BM_AbstractMugMesh100k)->Unit(benchmark::kMillisecond);

    void BM_AbstractCloud20k(benchmark::State &state)
    {
        ompl::RNG rng(7);
        const ompl_grasp_test::AbstractionCase c =
            ompl_grasp_test::noisyPrimitive(ShapeType::Cylinder, false, rng, 20000);
        const ObjectAbstractor abstractor;
        for (auto _ : state)
        {
            const Abstraction a = abstractor.abstract(c.cloud);
            benchmark::DoNotOptimize(a.parts.data());
        }
        state.counters["points"] = static_cast<double>(c.cloud.points.size());
    }
    BENCHMARK(BM_AbstractCloud20k)->Unit(benchmark::kMillisecond);

    void BM_AbstractMugCloud(benchmark::State &state)
    {
        ompl::RNG rng(3);
        const PointCloud cloud = ompl_grasp_test::mugCloud(rng, 3000);
        const ObjectAbstractor abstractor;
        std::size_t parts = 0;
        for (auto _ : state)
        {
            const Abstraction a = abstractor.abstract(cloud);
            parts = a.parts.size();
            benchmark::DoNotOptimize(a.parts.data());
        }
        state.counters["parts"] = static_cast<double>(parts);
    }
    BENCHMARK(BM_AbstractMugCloud)->Unit(benchmark::kMillisecond);

    /** Right category (and, on complete objects, all dimensions within 5 %) over \a runs objects per category. */
    void recognitionRate(int runs, bool verbose, const AbstractionOptions &options, int seedBase)
    {
        const ObjectAbstractor abstractor(options);
        int totalRight[2] = {0, 0}, totalRuns[2] = {0, 0}, dimsOk = 0;
        std::printf("recognition on generated primitives (1 %% noise, random pose, %d per category and view, "
                    "seeds %d+)\n",
                    runs, seedBase);
        std::printf("%-16s %10s %10s %12s\n", "category", "complete", "partial", "dims<=5%");
        for (ShapeType type : kTypes)
        {
            ompl::RNG rng(static_cast<std::uint_fast32_t>(seedBase + static_cast<int>(type)));
            int right[2] = {0, 0}, dims = 0;
            for (int partial = 0; partial < 2; ++partial)
                for (int i = 0; i < runs; ++i)
                {
                    const ompl_grasp_test::AbstractionCase c = ompl_grasp_test::noisyPrimitive(type, partial, rng);
                    const Abstraction a = abstractor.abstract(c.cloud);
                    const bool ok = a.parts.size() == 1 && !a.parts[0].convexPolyhedron &&
                                    a.parts[0].shape.type == type;
                    right[partial] += ok;
                    if (ok && !partial && ompl_grasp_test::dimensionError(c.truth, a.parts[0].shape) <= 0.05)
                        ++dims;
                    if (verbose && !ok)
                    {
                        std::printf("  miss %s%s: got %zu parts, %s;", shapeTypeName(type), partial ? " partial" : "",
                                    a.parts.size(),
                                    a.parts[0].convexPolyhedron ? "polyhedron" : shapeTypeName(a.parts[0].shape.type));
                        for (const auto &cand : a.candidates)
                            std::printf(" %s %.4f/%.4f", shapeTypeName(cand.shape.type), cand.fitRms / a.size,
                                        cand.score);
                        std::printf("\n");
                    }
                }
            std::printf("%-16s %9.1f%% %9.1f%% %11.1f%%\n", shapeTypeName(type), 100.0 * right[0] / runs,
                        100.0 * right[1] / runs, 100.0 * dims / runs);
            totalRight[0] += right[0];
            totalRight[1] += right[1];
            totalRuns[0] += runs;
            totalRuns[1] += runs;
            dimsOk += dims;
        }
        std::printf("%-16s %9.1f%% %9.1f%% %11.1f%%\n\n", "all", 100.0 * totalRight[0] / totalRuns[0],
                    100.0 * totalRight[1] / totalRuns[1], 100.0 * dimsOk / totalRuns[0]);
        std::fflush(stdout);
    }
    /** Right category on complete noisy primitives with a fraction of stray points added, uniform in their
        bounding box grown by 50 % (not a goal: scans have such points). */
    void outlierRate(int runs, const AbstractionOptions &options, int seedBase)
    {
        const ObjectAbstractor abstractor(options);
        for (const double fraction : {0.01, 0.03})
        {
            int right = 0, total = 0;
            for (ShapeType type : kTypes)
            {
                ompl::RNG rng(static_cast<std::uint_fast32_t>(seedBase + 100 + static_cast<int>(type)));
                for (int i = 0; i < runs; ++i)
                {
                    ompl_grasp_test::AbstractionCase c = ompl_grasp_test::noisyPrimitive(type, false, rng);
                    Eigen::Vector3d lo = c.cloud.points[0], hi = lo;
                    for (const auto &p : c.cloud.points)
                    {
                        lo = lo.cwiseMin(p);
                        hi = hi.cwiseMax(p);
                    }
                    const Eigen::Vector3d mid = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
                    const auto extra = static_cast<std::size_t>(fraction * c.cloud.points.size());
                    for (std::size_t k = 0; k < extra; ++k)
                        c.cloud.points.push_back(mid + Eigen::Vector3d(rng.uniformReal(-1, 1) * half.x(),
                                                                       rng.uniformReal(-1, 1) * half.y(),
                                                                       rng.uniformReal(-1, 1) * half.z()));
                    const Abstraction a = abstractor.abstract(c.cloud);
                    right += a.parts.size() == 1 && !a.parts[0].convexPolyhedron && a.parts[0].shape.type == type;
                    ++total;
                }
            }
            std::printf("with %.0f %% stray points (complete, %d per category): %.1f %% right category\n",
                        100.0 * fraction, runs, 100.0 * right / total);
        }
        std::printf("\n");
        std::fflush(stdout);
    }
}  // namespace

int main(int argc, char **argv)
{
    int runs = 100;
    bool verbose = false;
    AbstractionOptions options;
    int seedBase = 1000;
    // own options before Google Benchmark's: --recognition-runs N (0 skips), --verbose (print the misses),
    // --complexity-weight W, --volume-weight W and --robust-scale S (AbstractionOptions, recognition run only),
    // --seed-base S (the generator's seeds are S + category index; 1000 is the set the weights were tuned on)
    int out = 1;
    for (int i = 1; i < argc; ++i)
    {
        if (std::strcmp(argv[i], "--recognition-runs") == 0 && i + 1 < argc)
            runs = std::atoi(argv[++i]);
        else if (std::strcmp(argv[i], "--complexity-weight") == 0 && i + 1 < argc)
            options.complexityWeight = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--volume-weight") == 0 && i + 1 < argc)
            options.volumeWeight = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--robust-scale") == 0 && i + 1 < argc)
            options.robustScale = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--seed-base") == 0 && i + 1 < argc)
            seedBase = std::atoi(argv[++i]);
        else if (std::strcmp(argv[i], "--verbose") == 0)
            verbose = true;
        else
            argv[out++] = argv[i];
    }
    argc = out;
    if (runs > 0)
    {
        recognitionRate(runs, verbose, options, seedBase);
        outlierRate(std::max(1, runs / 5), options, seedBase);
    }
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
