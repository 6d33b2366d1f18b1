// ompl_grasp_benchmark: ompl::tools::Benchmark of grasp planners on one scene, with the timing breakdown and the
// execution duration as run properties. The .log loads in ompl_benchmark_statistics (scripts/bench-report.sh).
//
//   ompl_grasp_benchmark --robot URDF --scene YAML [--target ID] [--base X Y Z YAW] --planners A,B,...
//                        --runs N --time SEC --seed N --output FILE.log [--param PLANNER.key=value ...]
//                        [--validate-physics] [--target-velocity VX,VY,VZ] [--modelled-attempt-time SEC]
//
// A moving target (the scene's ompl_grasp.target_motion or --target-velocity) is benchmarked run by run with the
// interception loop of ompl_grasp_plan (runMovingBenchmark); its log has the same format, with the interception's
// times as run properties.
//
// Planner names: those of ompl_grasp_plan plus "Oracle" (RRTConnect to a fixed grasp found beforehand with
// BiGraspRRT: pure motion planning). Exit code 0 when the log was written, 2 on bad input. See docs/CLI.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/tools/benchmark/MachineSpecs.h>
#include <ompl/util/Time.h>

#include <ompl_grasp/ompl_grasp.h>

#include "tools/CommonOptions.h"
#include "tools/Physics.h"
#include "tools/PlanRunner.h"
#include "tools/SolveClock.h"

using namespace ompl_grasp;

namespace
{
    std::vector<std::string> splitList(const std::string &text)
    {
        std::vector<std::string> out;
        std::stringstream ss(text);
        std::string item;
        while (std::getline(ss, item, ','))
        {
            const auto b = item.find_first_not_of(" \t");
            const auto e = item.find_last_not_of(" \t");
            if (b != std::string::npos)
                out.push_back(item.substr(b, e - b + 1));
        }
        return out;
    }

    std::string num(double v)
    {
        std::ostringstream os;
        os << std::setprecision(9) << v;
        return os.str();
    }

    /** An ompl::tools::Benchmark whose results are filled by the caller (the moving-target runs, which OMPL's
        benchmark loop cannot run: each is an interception of several solves), written in OMPL's log format. */
    class RecordedBenchmark : public ompl::tools::Benchmark
    {
    public:
        using ompl::tools::Benchmark::Benchmark;
        CompleteExperiment &experiment()
        {
            return exp_;
        }
    };

    /** The benchmark of a moving target: per planner \a runs interceptions (tools::runPlan(), as ompl_grasp_plan
        plans them), each a run of the log with its plan time (all attempts), the interception's times and the
        breakdown. Progress on stderr. */
    void runMovingBenchmark(GraspProblem &problem, const tools::CommonOptions &common,
                            const std::vector<std::string> &names,
                            const std::map<std::string, std::vector<std::pair<std::string, std::string>>> &params,
                            unsigned int runs, double memory, const std::string &output, const std::string &name)
    {
        const auto t0 = std::chrono::steady_clock::now();
        RecordedBenchmark bench(problem.simpleSetup(), name);
        auto &exp = bench.experiment();
        exp.maxTime = common.plan.timeLimit;
        exp.maxMem = memory;
        exp.runCount = runs;
        exp.startTime = ompl::time::now();
        exp.seed = ompl::RNG::getSeed();
        exp.host = ompl::machine::getHostname();
        exp.cpuInfo = ompl::machine::getCPUInfo();
        {
            std::ostringstream setup;
            problem.simpleSetup().print(setup);
            exp.setupInfo = setup.str();
        }
        const Eigen::Vector3d v = *problem.targetVelocity();
        exp.parameters["scene VARCHAR(512)"] = common.plan.scene;
        exp.parameters["target VARCHAR(128)"] = problem.config().target;
        exp.parameters["scorer VARCHAR(16)"] = common.plan.scorer.empty() ? "epsilon" : common.plan.scorer;
        exp.parameters["target_velocity VARCHAR(64)"] = num(v.x()) + "," + num(v.y()) + "," + num(v.z());
        exp.parameters["modelled_attempt_time REAL"] = num(common.plan.modelledAttemptTime);
        const std::size_t total = static_cast<std::size_t>(runs) * names.size();
        std::size_t done = 0;
        for (const std::string &n : names)
        {
            ompl::tools::Benchmark::PlannerExperiment pe;
            pe.name = "geometric_" + n;
            for (unsigned int r = 0; r < runs; ++r)
            {
                tools::PlanOptions opt = common.plan;
                opt.planner = n;
                const auto it = params.find(n);
                if (it != params.end())
                    opt.params = it->second;
                const tools::PlanRecord rec = tools::runPlan(opt, common.execution);
                ompl::tools::Benchmark::RunProperties run;
                double solveTime = 0.0;
                for (const InterceptionAttempt &a : rec.interceptionAttempts)
                    solveTime += a.planTime;
                run["time REAL"] = num(rec.planTime);
                run["time_solve REAL"] = num(solveTime);
                run["time_interception REAL"] = num(rec.timeInterception);
                run["time_rrt REAL"] = num(rec.timeRrt);
                run["time_approach REAL"] = num(rec.timeApproach);
                run["time_scoring REAL"] = num(rec.timeScoring);
                run["time_ik REAL"] = num(rec.timeIk);
                run["grasp_attempts INTEGER"] = std::to_string(rec.graspAttempts);
                run["goal_roots INTEGER"] = std::to_string(rec.goalRoots);
                run["interception_attempts INTEGER"] = std::to_string(rec.interceptionAttempts.size());
                run["modelled_plan_time REAL"] = rec.modelledPlanTime > 0.0 ? num(rec.modelledPlanTime) : "";
                run["solved BOOLEAN"] = rec.success ? "1" : "0";
                run["approximate solution BOOLEAN"] = "0";
                run["status ENUM"] = std::to_string(static_cast<int>(
                    rec.success ? ompl::base::PlannerStatus::EXACT_SOLUTION : ompl::base::PlannerStatus::TIMEOUT));
                run["grasp_valid BOOLEAN"] = rec.success && rec.grasp.valid ? "1" : "0";
                auto ifSolved = [&](double x) { return rec.success ? num(x) : std::string(); };
                run["grasp_quality REAL"] = rec.success ? num(rec.grasp.quality) : "";
                run["solution length REAL"] = ifSolved(rec.pathLength);
                run["interception_time REAL"] = ifSolved(rec.interceptionTime);
                run["grasp_time REAL"] = ifSolved(rec.graspTime);
                run["execution_start REAL"] = ifSolved(rec.executionStart);
                run["transfer_duration REAL"] = ifSolved(rec.transferDuration);
                run["execution_duration REAL"] = ifSolved(rec.executionDuration);
                run["execution_lower_bound REAL"] = ifSolved(rec.executionLowerBound);
                run["plan_and_execute_time REAL"] = ifSolved(rec.executionStart + rec.executionDuration);
                run["tracking_speed_ratio REAL"] = ifSolved(rec.trackingSpeedRatio);
                pe.runs.push_back(run);
                ++done;
                std::ostringstream progress;
                progress << "[" << done << "/" << total << "] " << n << " run " << r + 1 << "/" << runs << ": "
                         << (rec.success ? "intercepted" : "not intercepted") << " in " << std::fixed
                         << std::setprecision(4) << rec.planTime << " s (" << rec.interceptionAttempts.size()
                         << " attempts)";
                if (rec.success)
                    progress << ", interception at " << std::setprecision(3) << rec.interceptionTime << " s";
                else
                    progress << ": " << rec.reason.substr(0, 160);
                std::cerr << progress.str() << "\n";
            }
            exp.planners.push_back(pe);
        }
        exp.totalDuration = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!bench.saveResultsToFile(output.c_str()))
            throwError("--output ", output, ": could not write the benchmark log");
        std::cerr << "wrote " << output << " (" << total << " moving-target runs)\n";
    }

    std::string stem(const std::string &path)
    {
        std::string s = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
        const auto dot = s.find_last_of('.');
        if (dot != std::string::npos)
            s = s.substr(0, dot);
        for (char &c : s)
            if (c == ' ')
                c = '_';
        return s;
    }
}  // namespace

int main(int argc, char **argv)
{
    CLI::App app{"ompl_grasp_benchmark: ompl::tools::Benchmark of grasp planners with the timing breakdown"};
    tools::CommonOptions common;
    tools::PlanOptions &opt = common.plan;
    std::string plannerList, output;
    unsigned int runs = 10;
    double oracleTime = 30.0, memory = 4096.0;
    bool noExecution = false;
    std::string targetVelocity;
    tools::addCommonOptions(app, common, "planner parameter PLANNER.key=value (repeatable)",
                            "lift and shake each run's grasp in MuJoCo (physics_pass, physics_drift)");
    app.add_option("--planners", plannerList, "comma-separated planner names (GraspRRT, BiGraspRRT, RRTConnect, RRT, "
                                              "RRTstar, PRM, KPIECE1, BiTRRT, Oracle)")
        ->required();
    app.add_option("--runs", runs, "runs per planner")->required();
    app.add_option("--output", output, "benchmark log to write (.log)")->required();
    app.add_option("--oracle-time", oracleTime, "time (s) BiGraspRRT may take to find the Oracle's grasp");
    app.add_option("--memory", memory, "memory limit per run (MB)");
    app.add_flag("--no-execution", noExecution, "skip the execution trajectory (execution_* properties empty)");
    app.add_option("--target-velocity", targetVelocity,
                   "VX,VY,VZ (m/s): the target moves (overrides the scene's target_motion): every run an interception");
    app.add_option("--modelled-attempt-time", opt.modelledAttemptTime,
                   "SEC > 0: a moving target's interception on the modelled clock (each attempt counts SEC s)");
    const int parsed = tools::parseCommandLine(app, argc, argv);
    if (parsed >= 0)
        return parsed;

    try
    {
        tools::applyCommonOptions(common);  // seeds ompl::RNG before anything random exists
        const double timeLimit = opt.timeLimit;
        if (runs < 1)
            throwError("--runs must be >= 1");
        if (!(timeLimit > 0.0) || !std::isfinite(timeLimit))
            throwError("--time must be a finite number of seconds > 0, got ", timeLimit);
        if (!(oracleTime > 0.0) || !std::isfinite(oracleTime))
            throwError("--oracle-time must be > 0, got ", oracleTime);
        const std::vector<std::string> names = splitList(plannerList);
        if (names.empty())
            throwError("--planners: no planner given");
        std::set<std::string> seen;
        for (const auto &n : names)
        {
            if (!seen.insert(n).second)
                throwError("--planners: '", n, "' is listed twice");
            if (n != "Oracle" && std::find(tools::plannerNames().begin(), tools::plannerNames().end(), n) ==
                                     tools::plannerNames().end())
                throwError("--planners: unknown planner '", n, "' (known: GraspRRT, BiGraspRRT, RRTConnect, RRT, "
                           "RRTstar, PRM, KPIECE1, BiTRRT, Oracle)");
        }
        std::map<std::string, std::vector<std::pair<std::string, std::string>>> plannerParams;
        for (const std::string &p : common.params)
        {
            const auto dot = p.find('.');
            const auto eq = p.find('=');
            if (dot == std::string::npos || (eq != std::string::npos && eq < dot))
                throwError("--param: expected PLANNER.key=value, got '", p, "'");
            const std::string planner = p.substr(0, dot);
            if (!seen.count(planner))
                throwError("--param ", p, ": planner '", planner, "' is not in --planners");
            plannerParams[planner].push_back(tools::parseKeyValue(p.substr(dot + 1), "--param " + p));
        }
        {
            std::ofstream probe(output, std::ios::app);
            if (!probe)
                throwError("--output ", output, ": cannot open for writing");
        }

        if (!targetVelocity.empty())
            opt.targetVelocity = tools::parseTargetVelocity(targetVelocity);
        if (!(opt.modelledAttemptTime >= 0.0) || !std::isfinite(opt.modelledAttemptTime))
            throwError("--modelled-attempt-time: expected a finite number of seconds >= 0, got ",
                       opt.modelledAttemptTime);
        GraspProblem problem(tools::makeProblemConfig(opt));
        problem.requireStartState();
        // ompl::tools::Benchmark runs one planner on one fixed problem: a moving target needs the interception loop
        if (problem.targetVelocity())
        {
            if (seen.count("Oracle"))
                throwError("--planners: Oracle is not available for a moving target (its grasp would be on the "
                           "target's pose at one time only)");
            if (common.validatePhysics)
                throwError("--validate-physics: not available for a moving target (the MuJoCo check replays a "
                           "static object)");
            runMovingBenchmark(problem, common, names, plannerParams, runs, memory, output,
                               "ompl_grasp_" + stem(opt.scene) + "_" + problem.config().target + "_moving");
            return 0;
        }
        auto &ss = problem.simpleSetup();
        const GraspGoalRegionPtr &region = problem.goalRegion();

        Grasp oracleGrasp;
        if (seen.count("Oracle"))
        {
            if (!tools::findReachableGrasp(problem, oracleTime, oracleGrasp))
            {
                std::cerr << "error: Oracle: BiGraspRRT found no reachable grasp in " << oracleTime
                          << " s: " << region->failureReason() << "\n";
                return 1;
            }
            std::cerr << "Oracle grasp: quality " << oracleGrasp.quality << ", " << oracleGrasp.contacts.size()
                      << " contacts\n";
        }

        ompl::tools::Benchmark bench(ss, "ompl_grasp_" + stem(opt.scene) + "_" + problem.config().target);
        bench.addExperimentParameter("scene", "VARCHAR(512)", opt.scene);
        bench.addExperimentParameter("target", "VARCHAR(128)", problem.config().target);
        bench.addExperimentParameter("scorer", "VARCHAR(16)", opt.scorer.empty() ? "epsilon" : opt.scorer);
        std::vector<ompl::base::PlannerPtr> planners;
        for (const auto &n : names)
        {
            ompl::base::PlannerPtr p;
            if (n == "Oracle")
                p = std::make_shared<tools::TimedPlanner<tools::OraclePlanner>>(problem.spaceInformation(), oracleGrasp,
                                                                                region);
            else
            {
                p = tools::makePlanner(n, problem.spaceInformation(), /*timed=*/true);
                if (tools::isGraspPlanner(n) && !opt.scorer.empty())
                    tools::setPlannerParams(*p, {{"scorer", opt.scorer}});
            }
            tools::setPlannerParams(*p, plannerParams[n]);
            planners.push_back(p);
            bench.addPlanner(p);
        }
        ss.setPlanner(planners.front());

        const std::size_t total = static_cast<std::size_t>(runs) * planners.size();
        std::size_t done = 0;
        std::map<const ompl::base::Planner *, unsigned int> runOf;
        GraspGoalStatistics before;
        bench.setPreRunEvent([&](const ompl::base::PlannerPtr &) {
            region->clear();  // independent runs: no grasps from earlier runs
            ss.getProblemDefinition()->clearSolutionPaths();
            before = region->statistics();
        });
        bench.setPostRunEvent([&](const ompl::base::PlannerPtr &planner, ompl::tools::Benchmark::RunProperties &run) {
            double planTime = 0.0;
            try
            {
                planTime = std::stod(run["time REAL"]);
            }
            catch (const std::exception &)
            {
            }
            // the planner's own solve() time (tools/SolveClock.h); OMPL's "time" pads it by up to ~1.2 ms
            const auto *clock = dynamic_cast<const tools::SolveClock *>(planner.get());
            if (clock)
                run["time_solve REAL"] = num(clock->lastSolveSeconds());
            const double solveTime = clock ? clock->lastSolveSeconds() : planTime;
            const tools::Breakdown b = tools::computeBreakdown(*planner, solveTime, before, region->statistics());
            const bool own = dynamic_cast<const BiGraspRRT *>(planner.get()) != nullptr;
            if (!own)
            {
                run["time_rrt REAL"] = num(b.rrt);
                run["time_approach REAL"] = num(b.approach);
                run["time_scoring REAL"] = num(b.scoring);
                run["time_ik REAL"] = num(b.ik);
                run["grasp_attempts INTEGER"] = std::to_string(b.graspAttempts);
                run["goal_roots INTEGER"] = std::to_string(planner->getName() == "Oracle" ? 1 : b.goalRoots);
            }
            std::string quality, exec, bound, arm, totalTime, liftOk, physicsPass, physicsDrift, certified, certifyTime;
            const bool exact = ss.haveExactSolutionPath();
            bool graspValid = false;
            if (exact)
            {
                const GraspResult g = problem.graspResult();
                graspValid = g.valid;
                if (g.valid)
                {
                    quality = num(g.quality);
                    if (!noExecution)
                    {
                        const tools::Execution ex = tools::computeExecution(problem, g, common.execution);
                        if (ex.ok)
                        {
                            exec = num(ex.trajectory.duration);
                            bound = num(ex.lowerBound);
                            arm = num(ex.armMotionDuration);
                            totalTime = num(planTime + ex.seconds + ex.trajectory.duration);
                            liftOk = ex.liftOk ? "1" : "0";
                            if (common.execution.certify != tools::CertifyMode::Off)
                            {
                                certified = ex.certified ? "1" : "0";
                                certifyTime = num(ex.certifyTime);
                            }
                        }
                    }
                    if (common.validatePhysics)
                    {
                        try
                        {
                            const tools::PhysicsCheck pc = tools::checkPhysics(problem, g);
                            physicsPass = pc.pass ? "1" : "0";
                            physicsDrift = num(pc.drift);
                        }
                        catch (const Error &e)  // input the simulator refuses: this run's properties stay empty
                        {
                            std::cerr << planner->getName() << ": physics check not run: " << e.what() << "\n";
                        }
                    }
                }
            }
            if (!own || !exact)
                run["grasp_quality REAL"] = quality;
            run["grasp_valid BOOLEAN"] = graspValid ? "1" : "0";
            run["execution_duration REAL"] = exec;
            run["execution_lower_bound REAL"] = bound;
            run["arm_motion_duration REAL"] = arm;
            run["plan_and_execute_time REAL"] = totalTime;
            run["lift_ok BOOLEAN"] = liftOk;
            run["certified BOOLEAN"] = certified;
            run["time_certify REAL"] = certifyTime;
            if (common.validatePhysics)
            {
                run["physics_pass BOOLEAN"] = physicsPass;
                run["physics_drift REAL"] = physicsDrift;
            }
            ++done;
            const unsigned int r = ++runOf[planner.get()];
            std::ostringstream progress;
            progress << "[" << done << "/" << total << "] " << planner->getName() << " run " << r << "/" << runs
                     << ": " << (exact && graspValid ? "solved" : "not solved") << " in " << std::fixed
                     << std::setprecision(4) << planTime << " s";
            if (!exec.empty())
                progress << ", execution " << std::setprecision(3) << std::stod(exec) << " s";
            if (!physicsPass.empty())
                progress << ", physics " << (physicsPass == "1" ? "pass" : "FAIL") << " (drift "
                         << std::setprecision(3) << std::stod(physicsDrift) << " m)";
            std::cerr << progress.str() << "\n";
        });

        ompl::tools::Benchmark::Request req(timeLimit, memory, runs);
        req.displayProgress = false;
        req.saveConsoleOutput = false;
        req.simplify = false;  // the execution trajectory simplifies the path itself
        bench.benchmark(req);
        if (!bench.saveResultsToFile(output.c_str()))
            throwError("--output ", output, ": could not write the benchmark log");
        std::cerr << "wrote " << output << " (" << total << " runs)\n";
    }
    catch (const Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
