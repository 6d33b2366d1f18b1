/* ompl_grasp: what certified motion checking costs and what it catches on planned paths (a program, not a test).

   For each bundled scene it plans --runs grasps with BiGraspRRT twice:
   A. with OMPL's DiscreteMotionValidator at today's resolution (0.001 of the space extent, ~0.013 rad). Of the
      execution path (GraspProblem::executionPath) the transfer (start -> pre-grasp, hand open at spread 0) is
      checked again with that validator (SpaceInformation::checkMotion per segment), certified with
      CertifiedMotionValidator::certifyPath, and checked densely every --dense rad (default 1e-5) with the
      ArmValidityChecker; the straight approach (pre-grasp -> grasp, hand at the grasp's preshape, which the goal
      region checks at 0.01 rad steps) is certified and dense-checked with that hand.
   B. with CertifiedMotionValidator as the SpaceInformation's motion validator (every motion the planner and the
      goal region check is certified); its transfer is dense-checked the same way.
   Path check times are thread CPU time, the mean over --repeat rounds that cycle through all A paths of the scene
   with one validator per scene (so no path finds its own cached separating directions from the round before),
   after one warm-up round. Plan time is the thread CPU time of SimpleSetup::solve.

   Usage: bench_certify [--runs N] [--time SECONDS] [--seed S] [--scenes a,b,...] [--dense STEP] [--repeat K]
                        [--no-certified-planning] [--verbose]
   OMPL's RNG is seeded once (--seed, default 1); runs continue the random stream. Exit code 2 on bad options. */

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/CertifiedMotionValidator.h"

#include "bench_util.h"

namespace
{
    using ompl_grasp_bench::splitList;
    using ompl_grasp_bench::threadCpuSeconds;

    double median(std::vector<double> v)
    {
        if (v.empty())
            return std::nan("");
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    }

    double maxOf(const std::vector<double> &v)
    {
        return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
    }

    /** Dense check of a path every \a step rad: whether a state collides, and the longest run of colliding
        samples (rad along the path). */
    struct DenseResult
    {
        bool collides = false;
        double longestRun = 0.0;
    };

    DenseResult denseCheck(const ompl_grasp::ArmValidityChecker &checker, const ompl::geometric::PathGeometric &path,
                           double step)
    {
        DenseResult r;
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
        {
            const ompl_grasp::ArmVector a = ompl_grasp::ArmStateSpace::toArm(path.getState(i));
            const ompl_grasp::ArmVector b = ompl_grasp::ArmStateSpace::toArm(path.getState(i + 1));
            const double len = (b - a).norm();
            const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
            double run = 0.0;
            for (int k = 0; k <= n; ++k)
            {
                const double t = static_cast<double>(k) / n;
                if (!checker.isValid(ompl_grasp::ArmVector(a + t * (b - a))))
                {
                    r.collides = true;
                    run += len / n;
                    r.longestRun = std::max(r.longestRun, run);
                }
                else
                    run = 0.0;
            }
        }
        return r;
    }

    /** The path without its last state (the transfer of an execution path: its last segment is the approach). */
    ompl::geometric::PathGeometric withoutLast(const ompl::geometric::PathGeometric &path)
    {
        ompl::geometric::PathGeometric out(path.getSpaceInformation());
        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
            out.append(path.getState(i));
        return out;
    }

    /** One planned A path: its problem (kept alive for its space information), transfer and approach. */
    struct Planned
    {
        std::shared_ptr<ompl_grasp::GraspProblem> problem;
        std::shared_ptr<ompl::geometric::PathGeometric> transfer;
        bool hasApproach = false;
        ompl_grasp::ArmVector preGrasp, grasp;
        Eigen::VectorXd preshape;
        double discreteUs = 0.0, certifyUs = 0.0;
    };

    struct Cell
    {
        int runs = 0, plannedB = 0;
        std::vector<Planned> planned;
        std::vector<double> planCpu, planCpuB, pathLength;
        int discreteRejects = 0;                    ///< transfers the discrete validator rejects on a re-check
        int certified = 0, collision = 0, minStep = 0, otherFail = 0;
        int denseHitsA = 0, denseHitsAccepted = 0;  ///< dense-colliding transfers (of which discrete-accepted)
        int denseHitsB = 0;
        std::vector<double> runsA;                  ///< longest colliding stretch of each colliding A transfer (rad)
        int approaches = 0, approachCertified = 0, approachDenseHits = 0, approachCertifiedHits = 0;
        std::uint64_t states = 0, distanceQueries = 0, segments = 0;
    };

    [[noreturn]] void usage(const std::string &message)
    {
        std::cerr << "bench_certify: " << message
                  << "\nusage: bench_certify [--runs N] [--time SECONDS] [--seed S] [--scenes a,b,...] [--dense STEP]"
                     " [--repeat K] [--no-certified-planning] [--verbose]\n";
        std::exit(2);
    }
}  // namespace

int main(int argc, char **argv)
{
    int runs = 20, repeat = 20;
    double planTime = 5.0, dense = 1e-5;
    unsigned long seed = 1;
    bool certifiedPlanning = true, verbose = false;
    std::vector<std::string> scenes = {"motion_bench_maker/table", "motion_bench_maker/box",
                                       "motion_bench_maker/bookshelf_small", "shape_sphere", "shape_ellipsoid",
                                       "shape_box", "shape_cylinder", "shape_capsule", "shape_cone",
                                       "shape_truncated_cone"};
    const std::string root = OMPL_GRASP_SOURCE_DIR;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc)
                usage(a + " needs a value");
            return argv[++i];
        };
        auto number = [&](const std::string &v) {
            char *end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !std::isfinite(x))
                usage(a + ": not a number: '" + v + "'");
            return x;
        };
        if (a == "--runs")
        {
            const double x = number(value());
            if (x < 1 || x != std::floor(x))
                usage("--runs must be a positive integer");
            runs = static_cast<int>(x);
        }
        else if (a == "--repeat")
        {
            const double x = number(value());
            if (x < 1 || x != std::floor(x))
                usage("--repeat must be a positive integer");
            repeat = static_cast<int>(x);
        }
        else if (a == "--time")
        {
            planTime = number(value());
            if (!(planTime > 0.0))
                usage("--time must be > 0");
        }
        else if (a == "--dense")
        {
            dense = number(value());
            if (!(dense > 0.0) || dense > 0.01)
                usage("--dense must be in (0, 0.01] rad");
        }
        else if (a == "--seed")
        {
            const double x = number(value());
            if (x < 0 || x != std::floor(x))
                usage("--seed must be a non-negative integer");
            seed = static_cast<unsigned long>(x);
        }
        else if (a == "--scenes")
            scenes = splitList(value());
        else if (a == "--no-certified-planning")
            certifiedPlanning = false;
        else if (a == "--verbose")
            verbose = true;
        else
            usage("unknown option '" + a + "'");
    }
    if (scenes.empty())
        usage("--scenes is empty");

    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    std::cout << "# bench_certify: " << runs << " BiGraspRRT runs per scene (" << planTime << " s limit), seed " << seed
              << ", dense check every " << dense << " rad, path checks timed as the mean of " << repeat
              << " calls (thread CPU)\n";
    std::map<std::string, Cell> cells;
    try
    {
        for (const auto &scene : scenes)
        {
            Cell &cell = cells[scene];
            for (int run = 0; run < runs; ++run)
            {
                ++cell.runs;
                ompl_grasp::GraspProblem::Config cfg;
                cfg.robot = root + "/robots/wam7_bh280.urdf";
                cfg.scene = root + "/scenes/" + scene + ".yaml";
                // A: discrete motion checking (today's default)
                {
                    auto problem = std::make_shared<ompl_grasp::GraspProblem>(cfg);
                    auto &ss = problem->simpleSetup();
                    auto si = ss.getSpaceInformation();
                    ss.setPlanner(std::make_shared<ompl_grasp::BiGraspRRT>(si));
                    const double c0 = threadCpuSeconds();
                    const auto status = ss.solve(planTime);
                    const double planCpu = threadCpuSeconds() - c0;
                    if (status == ompl::base::PlannerStatus::EXACT_SOLUTION)
                    {
                        cell.planCpu.push_back(planCpu);
                        Planned pl;
                        pl.problem = problem;
                        bool verified = false;
                        const ompl::geometric::PathGeometric exec = problem->executionPath(&verified);
                        pl.transfer = std::make_shared<ompl::geometric::PathGeometric>(exec);
                        if (verified && exec.getStateCount() >= 2)
                        {
                            const ompl_grasp::GraspResult g = problem->graspResult();
                            pl.hasApproach = true;
                            pl.preGrasp = ompl_grasp::ArmStateSpace::toArm(exec.getState(exec.getStateCount() - 2));
                            pl.grasp = ompl_grasp::ArmStateSpace::toArm(exec.getState(exec.getStateCount() - 1));
                            pl.preshape = g.preshape;
                            pl.transfer = std::make_shared<ompl::geometric::PathGeometric>(withoutLast(exec));
                        }
                        const auto &path = *pl.transfer;
                        cell.pathLength.push_back(path.length());
                        bool discreteOk = true;
                        for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
                            discreteOk = si->checkMotion(path.getState(i), path.getState(i + 1)) && discreteOk;
                        cell.discreteRejects += !discreteOk;
                        ompl_grasp::CertifiedMotionValidator cmv(si, *problem->validityChecker());
                        const ompl_grasp::PathCertificate pc = cmv.certifyPath(path);
                        cell.states += pc.stats.states;
                        cell.distanceQueries += pc.stats.distanceQueries;
                        cell.segments += pc.stats.segments;
                        if (pc.certified)
                            ++cell.certified;
                        else if (pc.failure.status == ompl_grasp::CertifyStatus::Collision)
                            ++cell.collision;
                        else if (pc.failure.status == ompl_grasp::CertifyStatus::MinStepReached)
                            ++cell.minStep;
                        else
                            ++cell.otherFail;
                        const DenseResult d = denseCheck(*problem->validityChecker(), path, dense);
                        if (d.collides)
                        {
                            ++cell.denseHitsA;
                            cell.denseHitsAccepted += discreteOk;
                            cell.runsA.push_back(d.longestRun);
                        }
                        std::string approachNote;
                        if (pl.hasApproach)
                        {
                            // the approach with the grasp's preshape (the hand the goal region checked it with)
                            ++cell.approaches;
                            auto handChecker = std::make_shared<ompl_grasp::ArmValidityChecker>(
                                si, problem->collisionScene(), pl.preshape);
                            ompl_grasp::CertifiedMotionValidator approach(si, *handChecker);
                            const ompl_grasp::SegmentCertificate ac = approach.certify(pl.preGrasp, pl.grasp);
                            ompl::geometric::PathGeometric seg(si);
                            seg.append(exec.getState(exec.getStateCount() - 2));
                            seg.append(exec.getState(exec.getStateCount() - 1));
                            const DenseResult da = denseCheck(*handChecker, seg, dense);
                            cell.approachCertified += ac.certified();
                            cell.approachDenseHits += da.collides;
                            cell.approachCertifiedHits += ac.certified() && da.collides;
                            approachNote = std::string("; approach ") + ompl_grasp::certifyStatusName(ac.status) +
                                           (da.collides ? ", dense COLLIDES" : ", dense free");
                        }
                        if (verbose || d.collides || !pc.certified)
                            std::cout << scene << " run " << run << " A: plan " << 1e3 * planCpu << " ms, transfer "
                                      << path.getStateCount() << " states, " << path.length() << " rad, discrete "
                                      << (discreteOk ? "accepts" : "REJECTS") << "; "
                                      << pc.describe(*problem->collisionScene()) << " (" << pc.stats.states
                                      << " states, " << pc.stats.distanceQueries << " distance queries); dense "
                                      << (d.collides ? "COLLIDES over " + std::to_string(d.longestRun) + " rad"
                                                     : std::string("free"))
                                      << approachNote << "\n";
                        cell.planned.push_back(std::move(pl));
                    }
                    else if (verbose)
                        std::cout << scene << " run " << run << " A: no solution\n";
                }
                // B: every motion certified
                if (certifiedPlanning)
                {
                    ompl_grasp::GraspProblem problem(cfg);
                    auto &ss = problem.simpleSetup();
                    auto si = ss.getSpaceInformation();
                    si->setMotionValidator(
                        std::make_shared<ompl_grasp::CertifiedMotionValidator>(si, *problem.validityChecker()));
                    ss.setPlanner(std::make_shared<ompl_grasp::BiGraspRRT>(si));
                    const double c0 = threadCpuSeconds();
                    const auto status = ss.solve(planTime);
                    const double planCpu = threadCpuSeconds() - c0;
                    if (status == ompl::base::PlannerStatus::EXACT_SOLUTION)
                    {
                        ++cell.plannedB;
                        cell.planCpuB.push_back(planCpu);
                        bool verified = false;
                        const ompl::geometric::PathGeometric exec = problem.executionPath(&verified);
                        const ompl::geometric::PathGeometric path =
                            verified && exec.getStateCount() >= 2 ? withoutLast(exec) : exec;
                        const DenseResult d = denseCheck(*problem.validityChecker(), path, dense);
                        cell.denseHitsB += d.collides;
                        std::string note;
                        if (d.collides)
                        {
                            // which segment, and what the validator says about it now
                            ompl_grasp::CertifiedMotionValidator cmv(si, *problem.validityChecker());
                            const ompl_grasp::PathCertificate pc = cmv.certifyPath(path);
                            note = std::string(verified ? " (execution path verified" : " (raw solution path") +
                                   ", " + std::to_string(path.getStateCount()) + " states; re-certified: " +
                                   pc.describe(*problem.collisionScene()) + ")";
                        }
                        if (verbose || d.collides)
                            std::cout << scene << " run " << run << " B" << note << ": plan " << 1e3 * planCpu << " ms, dense "
                                      << (d.collides ? "COLLIDES over " + std::to_string(d.longestRun) + " rad"
                                                     : std::string("free"))
                                      << "\n";
                    }
                    else if (verbose)
                        std::cout << scene << " run " << run << " B: no solution\n";
                }
            }
            // Timing: rounds through all A transfers of the scene, one validator for all of them.
            if (cell.planned.empty())
                continue;
            const auto &first = *cell.planned.front().problem;
            ompl_grasp::CertifiedMotionValidator cmv(first.spaceInformation(), *first.validityChecker());
            for (int round = -1; round < repeat; ++round)
                for (Planned &pl : cell.planned)
                {
                    const auto &path = *pl.transfer;
                    const auto si = pl.problem->spaceInformation();
                    double t0 = threadCpuSeconds();
                    bool ok = true;
                    for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i)
                        ok = si->checkMotion(path.getState(i), path.getState(i + 1)) && ok;
                    const double discrete = threadCpuSeconds() - t0;
                    t0 = threadCpuSeconds();
                    ok = cmv.certifyPath(path).certified && ok;
                    const double certify = threadCpuSeconds() - t0;
                    if (round >= 0)
                    {
                        pl.discreteUs += 1e6 * discrete / repeat;
                        pl.certifyUs += 1e6 * certify / repeat;
                    }
                }
        }
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "bench_certify: " << e.what() << "\n";
        return 2;
    }

    std::cout << "\n| scene | plans A | plan A ms | transfer rad | discrete us | certify us | certify/discrete "
                 "(median, max) | certify/plan | certified / collision / min step | dense hits A (discrete-accepted; "
                 "longest mrad) | approach certified, dense hits | plans B | plan B ms | dense hits B |\n"
                 "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::cout << std::fixed;
    int totalA = 0, hitsA = 0, hitsAccepted = 0, totalB = 0, hitsB = 0, totalApproach = 0, approachHits = 0,
        approachCertifiedHits = 0;
    std::vector<double> allRatio, allShare;
    for (const auto &scene : scenes)
    {
        const Cell &c = cells[scene];
        std::vector<double> discreteUs, certifyUs, ratio;
        for (const Planned &pl : c.planned)
        {
            discreteUs.push_back(pl.discreteUs);
            certifyUs.push_back(pl.certifyUs);
            ratio.push_back(pl.certifyUs / pl.discreteUs);
        }
        const int planned = static_cast<int>(c.planned.size());
        totalA += planned;
        hitsA += c.denseHitsA;
        hitsAccepted += c.denseHitsAccepted;
        totalB += c.plannedB;
        hitsB += c.denseHitsB;
        totalApproach += c.approaches;
        approachHits += c.approachDenseHits;
        approachCertifiedHits += c.approachCertifiedHits;
        allRatio.insert(allRatio.end(), ratio.begin(), ratio.end());
        const double share = median(certifyUs) * 1e-6 / median(c.planCpu);
        if (planned)
            allShare.push_back(share);
        std::cout << "| " << scene << " | " << planned << "/" << c.runs << " | " << std::setprecision(2)
                  << 1e3 * median(c.planCpu) << " | " << median(c.pathLength) << " | " << std::setprecision(0)
                  << median(discreteUs) << " | " << median(certifyUs) << " | " << std::setprecision(2) << median(ratio)
                  << ", " << maxOf(ratio) << " | " << std::setprecision(1) << 100.0 * share << " % | " << c.certified
                  << " / " << c.collision << " / " << c.minStep
                  << (c.otherFail ? " (+" + std::to_string(c.otherFail) + " other)" : std::string()) << " | "
                  << c.denseHitsA << " (" << c.denseHitsAccepted << "; " << std::setprecision(1)
                  << 1e3 * maxOf(c.runsA) << ") | " << c.approachCertified << "/" << c.approaches << ", "
                  << c.approachDenseHits << " | ";
        if (certifiedPlanning)
            std::cout << c.plannedB << "/" << c.runs << " | " << std::setprecision(2) << 1e3 * median(c.planCpuB)
                      << " | " << c.denseHitsB << " |\n";
        else
            std::cout << "- | - | - |\n";
    }
    std::cout << std::setprecision(2) << "\nall scenes: certify/discrete median " << median(allRatio) << " (max "
              << maxOf(allRatio) << "); certify / median plan time: max over scenes " << 100.0 * maxOf(allShare)
              << " %; dense-check collisions: " << hitsA << " of " << totalA << " discrete-checked transfers ("
              << hitsAccepted << " accepted by a discrete re-check), " << approachHits << " of " << totalApproach
              << " approaches (" << approachCertifiedHits << " of them certified)";
    if (certifiedPlanning)
        std::cout << ", " << hitsB << " of " << totalB << " certified transfers";
    std::cout << "\n";
    return 0;
}
