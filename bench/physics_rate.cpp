/* ompl_grasp: physics pass rate of BiGraspRRT grasps on the bundled per-shape scenes (a program, not a test).

   For each scene (default every scenes/shape_*.yaml) and each scorer (epsilon, lp, harada) it plans --runs grasps
   with BiGraspRRT and validates each returned grasp with validateGraspPhysics(): the planned post-grasp motion
   (GraspProblem::postGraspMotion: lift, retreat, raise) replayed, then a shake of +-0.05 m at 1 Hz for 2 s fitted
   into the scene with the object attached; then it prints Markdown tables of the pass rates, the outcomes and the
   failure reasons.

   Usage: physics_rate [--runs N] [--time SECONDS] [--seed S] [--scenes a,b,...] [--scorers a,b,...]
                       [--mass KG] [--friction MU] [--torque NM] [--close-speed RAD_S] [--min-contacts N]
                       [--lock] [--backdrivable-fingers] [--unsynchronised-close] [--mu-safety K] [--obstacle-stop M] [--prefer-contacts N] [--no-centre]
                       [--circle-weight W] [--fallbacks PINCH,CIRCLE] [--fallback-pinches N]
                       [--vertical-lift] [--fixed-shake] [--verbose]
   A scene name is a file under scenes/ without .yaml (shape_box, confined_cupboard) or under
   scenes/motion_bench_maker/ (box, bookshelf_small), or a path ending in .yaml.
   --vertical-lift validates with a plain 0.1 m vertical lift instead of the planned post-grasp motion, and
   --fixed-shake shakes along world z by 0.05 m unchecked (PhysicsOptions::adaptShake = false): the validation of
   before issue 20, for comparison.
   --min-contacts N sets BiGraspRRT's min_contacts (default: the planner's 3); --lock sets
   PhysicsOptions::lockProximalOnBreakaway = true, --backdrivable-fingers PhysicsOptions::nonBackdrivableFingers = false,
   --unsynchronised-close PhysicsOptions::synchronisedClose = false;
   --mu-safety, --obstacle-stop, --prefer-contacts and --no-centre
   set GraspValidityOptions::frictionSafetyFactor, GraspGoalOptions::obstacleStopDistance (< 0 disables),
   GraspGoalOptions::preferredMinContacts and GraspGoalOptions::centreCirclePreshape = false, --circle-weight
   ApproachOptions::circlePreshapeWeight, --fallbacks GraspGoalOptions::fallbackAttempts,circleFallbackAttempts and
   --fallback-pinches GraspGoalOptions::fallbackPinches (ablations of the acceptance and sampling options).
   OMPL's RNG is seeded once (--seed, default 1): the whole program is deterministic for given arguments, and runs
   differ from each other because they continue the random stream. */

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/validity/PhysicsValidation.h"

#include "bench_util.h"

namespace
{
    using ompl_grasp_bench::splitList;
    using ompl_grasp_bench::threadCpuSeconds;

    /** The failure reason without numbers, for grouping ("the object drifted # m in the hand (limit # m)"). */
    std::string reasonClass(const std::string &reason)
    {
        std::string out;
        bool inNumber = false;
        for (char c : reason)
        {
            const bool digit = (c >= '0' && c <= '9') || ((c == '.' || c == '-' || c == 'e') && inNumber);
            if (digit)
            {
                if (!inNumber)
                    out += '#';
                inNumber = true;
            }
            else
            {
                inNumber = false;
                out += c;
            }
        }
        return out;
    }

    [[noreturn]] void badArgument(const std::string &option, const std::string &value, const char *expected)
    {
        std::cerr << "physics_rate: " << option << ": expected " << expected << ", got '" << value << "'\n";
        std::exit(2);
    }

    /** The whole of \a value as an integer, else exit 2 naming the option. */
    long intArg(const std::string &option, const std::string &value)
    {
        std::size_t used = 0;
        try
        {
            const long v = std::stol(value, &used);
            if (used == value.size())
                return v;
        }
        catch (const std::exception &)
        {
        }
        badArgument(option, value, "an integer");
    }

    /** The whole of \a value as a finite number, else exit 2 naming the option. */
    double doubleArg(const std::string &option, const std::string &value)
    {
        std::size_t used = 0;
        try
        {
            const double v = std::stod(value, &used);
            if (used == value.size() && std::isfinite(v))
                return v;
        }
        catch (const std::exception &)
        {
        }
        badArgument(option, value, "a finite number");
    }

    struct Cell
    {
        int planned = 0, notPlanned = 0, pass = 0;
        int retreats = 0;       // grasps whose post-grasp motion retreats (a lift limited by something above)
        int shakeAdjusted = 0;  // shakes moved to another axis, reduced or dropped
        double driftSum = 0.0, cpuSum = 0.0, simSum = 0.0, postCpuSum = 0.0;
        std::map<std::string, int> reasons;
        std::map<std::string, int> outcomes;  // toString(PhysicsOutcome) of the failures
    };

    /** A path ending in .yaml as given; else scenes/<name>.yaml, or scenes/motion_bench_maker/<name>.yaml when only
        that exists. */
    std::string scenePath(const std::string &root, const std::string &name)
    {
        if (name.size() > 5 && name.compare(name.size() - 5, 5, ".yaml") == 0)
            return name;
        const std::string direct = root + "/scenes/" + name + ".yaml";
        const std::string mbm = root + "/scenes/motion_bench_maker/" + name + ".yaml";
        return !std::filesystem::exists(direct) && std::filesystem::exists(mbm) ? mbm : direct;
    }
}  // namespace

int run(int argc, char **argv)
{
    int runs = 20;
    double planTime = 10.0;
    unsigned long seed = 1;
    bool verbose = false;
    bool centre = true;
    bool verticalLift = false;
    // ablations: unset = the library's default; set values are passed on as given (the library rejects bad ones)
    std::optional<int> minContacts, preferContacts, fallback, circleFallback, fallbackPinches;
    std::optional<double> muSafety, obstacleStop, circleWeight;
    std::vector<std::string> scenes, scorers{"epsilon", "lp", "harada"};
    ompl_grasp::PhysicsOptions options;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc)
            {
                std::cerr << a << " needs a value\n";
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--runs")
            runs = static_cast<int>(intArg(a, next()));
        else if (a == "--time")
            planTime = doubleArg(a, next());
        else if (a == "--seed")
            {
            const std::string v = next();
            const long s0 = intArg(a, v);
            if (s0 < 0)
                badArgument(a, v, "a seed >= 0");
            seed = static_cast<unsigned long>(s0);
        }
        else if (a == "--scenes")
            scenes = splitList(next());
        else if (a == "--scorers")
            scorers = splitList(next());
        else if (a == "--mass")
            options.objectMass = doubleArg(a, next());
        else if (a == "--friction")
            options.friction = doubleArg(a, next());
        else if (a == "--torque")
            options.fingerTorque = doubleArg(a, next());
        else if (a == "--min-contacts")
            minContacts = static_cast<int>(intArg(a, next()));
        else if (a == "--mu-safety")
            muSafety = doubleArg(a, next());
        else if (a == "--obstacle-stop")
            obstacleStop = doubleArg(a, next());
        else if (a == "--prefer-contacts")
            preferContacts = static_cast<int>(intArg(a, next()));
        else if (a == "--no-centre")
            centre = false;
        else if (a == "--fallback-pinches")
            fallbackPinches = static_cast<int>(intArg(a, next()));
        else if (a == "--circle-weight")
            circleWeight = doubleArg(a, next());
        else if (a == "--fallbacks")
        {
            const std::vector<std::string> f = splitList(next());
            if (f.size() != 2)
            {
                std::cerr << "physics_rate: --fallbacks needs two comma-separated counts (pinch,circle)\n";
                return 2;
            }
            fallback = static_cast<int>(intArg(a, f[0]));
            circleFallback = static_cast<int>(intArg(a, f[1]));
        }
        else if (a == "--lock")
            options.lockProximalOnBreakaway = true;
        else if (a == "--backdrivable-fingers")
            options.nonBackdrivableFingers = false;
        else if (a == "--unsynchronised-close")
            options.synchronisedClose = false;
        else if (a == "--vertical-lift")
            verticalLift = true;
        else if (a == "--fixed-shake")
            options.adaptShake = false;
        else if (a == "--close-speed")
            options.closeSpeed = doubleArg(a, next());
        else if (a == "--verbose")
            verbose = true;
        else
        {
            std::cerr << "usage: physics_rate [--runs N] [--time S] [--seed S] [--scenes a,b] [--scorers a,b] "
                         "[--mass KG] [--friction MU] [--torque NM] [--close-speed RAD_S] [--min-contacts N] [--lock] [--backdrivable-fingers] [--unsynchronised-close] "
                         "[--mu-safety K] [--obstacle-stop M] [--prefer-contacts N] [--no-centre] [--circle-weight W] [--fallbacks A,B] "
                         "[--fallback-pinches N] [--vertical-lift] [--fixed-shake] [--verbose]\n";
            return 2;
        }
    }
    if (runs < 1)
        badArgument("--runs", std::to_string(runs), "a count >= 1");
    if (!(planTime > 0.0))
        badArgument("--time", std::to_string(planTime), "a time > 0 (s)");
    const std::string root = OMPL_GRASP_SOURCE_DIR;
    if (scenes.empty())
    {
        for (const auto &e : std::filesystem::directory_iterator(root + "/scenes"))
        {
            const std::string name = e.path().stem().string();
            if (e.path().extension() == ".yaml" && name.rfind("shape_", 0) == 0)
                scenes.push_back(name);
        }
        std::sort(scenes.begin(), scenes.end());
    }

    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    std::map<std::pair<std::string, std::string>, Cell> cells;
    std::map<std::pair<long, std::size_t>, std::pair<int, int>> byGraspType;  // (spread deg, contacts) -> (n, pass)
    std::map<std::string, std::pair<int, int>> byRule;                          // approach rule -> (n, pass)
    std::cout << "# physics_rate: " << runs << " BiGraspRRT runs (" << planTime
              << " s each) per scene and scorer, seed " << seed << ", min_contacts "
              << (minContacts ? std::to_string(*minContacts) : std::string("default")) << "; object "
              << options.objectMass << " kg, mu " << options.friction << ", finger torque " << options.fingerTorque
              << " N m" << (options.lockProximalOnBreakaway ? ", locked proximal" : "")
              << (options.nonBackdrivableFingers ? "" : ", backdrivable fingers")
              << (options.synchronisedClose ? "" : ", unsynchronised close") << "\n";
    for (const auto &scene : scenes)
        for (const auto &scorer : scorers)
        {
            Cell &cell = cells[{scene, scorer}];
            for (int run = 0; run < runs; ++run)
            {
                ompl_grasp::GraspProblem::Config cfg;
                cfg.robot = root + "/robots/wam7_bh280.urdf";
                cfg.scene = scenePath(root, scene);
                cfg.goal.scorer = scorer;
                cfg.goal.grasp.frictionSafetyFactor = muSafety.value_or(cfg.goal.grasp.frictionSafetyFactor);
                cfg.goal.obstacleStopDistance = obstacleStop.value_or(cfg.goal.obstacleStopDistance);
                cfg.goal.centreCirclePreshape = centre;
                cfg.goal.preferredMinContacts = preferContacts.value_or(cfg.goal.preferredMinContacts);
                cfg.goal.approach.circlePreshapeWeight =
                    circleWeight.value_or(cfg.goal.approach.circlePreshapeWeight);
                cfg.goal.fallbackAttempts = fallback.value_or(cfg.goal.fallbackAttempts);
                cfg.goal.circleFallbackAttempts = circleFallback.value_or(cfg.goal.circleFallbackAttempts);
                cfg.goal.fallbackPinches = fallbackPinches.value_or(cfg.goal.fallbackPinches);
                ompl_grasp::GraspProblem problem(cfg);
                auto planner = std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation());
                planner->setScorer(scorer);  // the planner applies its own scorer parameter in solve()
                if (minContacts)
                    planner->setMinContacts(*minContacts);
                problem.simpleSetup().setPlanner(planner);
                const auto status = problem.simpleSetup().solve(planTime);
                const ompl_grasp::GraspResult g = problem.graspResult();
                if (status != ompl::base::PlannerStatus::EXACT_SOLUTION || !g.valid)
                {
                    ++cell.notPlanned;
                    if (verbose)
                        std::cout << scene << " " << scorer << " run " << run << ": no grasp (" << g.reason << ")\n";
                    continue;
                }
                ++cell.planned;
                const double p0 = threadCpuSeconds();
                const ompl_grasp::PostGraspMotion post = problem.postGraspMotion(g);
                cell.postCpuSum += threadCpuSeconds() - p0;
                ompl_grasp::PhysicsMotion motion;
                if (post.ok && !verticalLift)
                    motion.postGrasp = {{"lift", post.lift}, {"retreat", post.retreat}, {"raise", post.raise}};
                if (post.retreatDistance > 0.0)
                    ++cell.retreats;
                const double c0 = threadCpuSeconds();
                const ompl_grasp::PhysicsResult r =
                    ompl_grasp::validateGraspPhysics(*problem.robotModel(), problem.scene().objects,
                                                     problem.config().target, g.preGraspState, g.graspState,
                                                     g.preshape, g.handJoints, motion, options);
                const double cpu = threadCpuSeconds() - c0;
                if (!r.shakeNote.empty())
                    ++cell.shakeAdjusted;
                cell.cpuSum += cpu;
                cell.simSum += r.simulatedTime;
                cell.driftSum += r.drift;
                auto &type = byGraspType[{std::lround(g.spread * 180.0 / M_PI), g.contacts.size()}];
                std::string ruleName = "unknown rule";
                std::string links;
                {
                    ompl_grasp::Grasp stored;
                    const auto &region = problem.goalRegion();
                    if (region->graspForState(g.graspState, stored) && stored.rule >= 0)
                        ruleName = region->ruleName(stored.rule);
                    for (const auto &c : g.contacts)
                        links += (links.empty() ? "" : " ") +
                                 (c.link >= 0 ? problem.robotModel()->links()[static_cast<std::size_t>(c.link)].name
                                              : std::string("?"));
                }
                auto &rule = byRule[ruleName];
                ++type.first;
                ++rule.first;
                if (r.pass)
                {
                    ++cell.pass;
                    ++type.second;
                    ++rule.second;
                }
                else
                {
                    ++cell.reasons[reasonClass(r.reason)];
                    ++cell.outcomes[ompl_grasp::toString(r.outcome)];
                }
                if (verbose)
                {
                    std::cout << scene << " " << scorer << " run " << run << ": " << (r.pass ? "PASS" : "FAIL")
                              << " drift " << std::setprecision(3) << r.drift << " m, spread " << g.spread
                              << ", planned contacts " << g.contacts.size() << ", sim contacts " << r.handContacts
                              << ", quality " << g.quality << ", cpu " << cpu << " s, rule " << ruleName
                              << ", contacts [" << links << "], touch travel";
                    // proximal travel (rad) at which each finger first touched (its closed proximal angle), - if none
                    const char *prox[3] = {"bh_j12", "bh_j22", "bh_j32"};
                    const char *fl[3] = {"bh_f1", "bh_f2", "bh_f3"};
                    for (int f = 0; f < 3; ++f)
                    {
                        const int hi = problem.robotModel()->handJointIndex(prox[f]);
                        const bool touched = links.find(fl[f]) != std::string::npos;
                        std::cout << " ";
                        if (touched && hi >= 0)
                            std::cout << std::setprecision(2) << g.handJoints[hi] - g.preshape[hi];
                        else
                            std::cout << "-";
                    }
                    // planning-time contact geometry: height above the centre of mass (mm) and elevation of the
                    // inward normal (deg, > 0: the contact pushes the object up) per contact
                    {
                        const Eigen::Vector3d com = problem.goalRegion()->graspChecker().center();
                        std::cout << ", geometry [";
                        for (std::size_t k = 0; k < g.contacts.size(); ++k)
                        {
                            const auto &c = g.contacts[k];
                            const Eigen::Vector3d n = c.normal.normalized();
                            std::cout << (k ? " " : "") << std::setprecision(3) << 1e3 * (c.position.z() - com.z())
                                      << "/" << std::setprecision(2)
                                      << std::asin(std::max(-1.0, std::min(1.0, n.z()))) * 180.0 / M_PI;
                        }
                        std::cout << "]";
                    }
                    std::cout << ", post-grasp lift " << post.liftHeight << " m, retreat " << post.retreatDistance
                              << " m, raise " << post.raiseHeight << " m"
                              << (post.ok ? "" : " (not ok: " + post.reason + ")");
                    if (!r.shakeNote.empty())
                        std::cout << ", shake: " << r.shakeNote;
                    if (!r.pass)
                        std::cout << " -- " << r.reason;
                    // full-precision replay line: scene, pre-grasp, grasp, preshape, closed hand
                    std::ostringstream rep;
                    rep << std::setprecision(17) << "\n   replay " << scene;
                    for (int k = 0; k < ompl_grasp::kArmDof; ++k)
                        rep << " " << g.preGraspState[k];
                    for (int k = 0; k < ompl_grasp::kArmDof; ++k)
                        rep << " " << g.graspState[k];
                    for (int k = 0; k < g.preshape.size(); ++k)
                        rep << " " << g.preshape[k];
                    for (int k = 0; k < g.handJoints.size(); ++k)
                        rep << " " << g.handJoints[k];
                    // full planning-time contact set (world frame): centre of mass, then per contact link name,
                    // p_WC and the inward unit normal
                    {
                        const Eigen::Vector3d com = problem.goalRegion()->graspChecker().center();
                        rep << "\n   contacts " << scene << " com " << com.x() << " " << com.y() << " " << com.z();
                        for (const auto &c : g.contacts)
                        {
                            const Eigen::Vector3d n = c.normal.normalized();
                            rep << " | "
                                << (c.link >= 0 ? problem.robotModel()->links()[static_cast<std::size_t>(c.link)].name
                                                : std::string("?"))
                                << " " << c.position.x() << " " << c.position.y() << " " << c.position.z() << " "
                                << n.x() << " " << n.y() << " " << n.z() << " " << c.mu;
                        }
                    }
                    std::cout << rep.str() << "\n";
                    std::cout.flush();
                }
            }
        }

    std::cout << "\n| scene | scorer | grasps | pass | rate | mean drift (mm) | CPU s / validation | sim s |\n"
              << "|---|---|---|---|---|---|---|---|\n";
    int totalPlanned = 0, totalPass = 0;
    double totalCpu = 0.0;
    std::map<std::string, int> allReasons;
    std::map<std::string, std::pair<int, int>> perScorer;
    for (const auto &scene : scenes)
        for (const auto &scorer : scorers)
        {
            const Cell &c = cells[{scene, scorer}];
            totalPlanned += c.planned;
            totalPass += c.pass;
            totalCpu += c.cpuSum;
            perScorer[scorer].first += c.planned;
            perScorer[scorer].second += c.pass;
            for (const auto &kv : c.reasons)
                allReasons[scene + ": " + kv.first] += kv.second;
            const double n = std::max(1, c.planned);
            std::cout << "| " << scene << " | " << scorer << " | " << c.planned;
            if (c.notPlanned)
                std::cout << " (+" << c.notPlanned << " unsolved)";
            std::cout << " | " << c.pass << " | " << std::fixed << std::setprecision(1)
                      << (c.planned ? 100.0 * c.pass / c.planned : 0.0) << " % | " << std::setprecision(2)
                      << 1e3 * c.driftSum / n << " | " << std::setprecision(3) << c.cpuSum / n << " | "
                      << std::setprecision(2) << c.simSum / n << " |\n";
            std::cout.unsetf(std::ios::floatfield);
        }
    // per scene over all scorers: planned, held, failures by outcome, retreats and adjusted shakes
    std::cout << "\n| scene | planned | held | rate | failures | retreats | shake adjusted | post-grasp ms |\n"
              << "|---|---|---|---|---|---|---|---|\n";
    for (const auto &scene : scenes)
    {
        Cell sum;
        for (const auto &scorer : scorers)
        {
            const Cell &c = cells[{scene, scorer}];
            sum.planned += c.planned;
            sum.notPlanned += c.notPlanned;
            sum.pass += c.pass;
            sum.retreats += c.retreats;
            sum.shakeAdjusted += c.shakeAdjusted;
            sum.postCpuSum += c.postCpuSum;
            for (const auto &kv : c.outcomes)
                sum.outcomes[kv.first] += kv.second;
        }
        std::string failures;
        for (const auto &kv : sum.outcomes)
            failures += (failures.empty() ? "" : ", ") + std::to_string(kv.second) + " " + kv.first;
        std::cout << "| " << scene << " | " << sum.planned;
        if (sum.notPlanned)
            std::cout << " (+" << sum.notPlanned << " unsolved)";
        std::cout << " | " << sum.pass << " | " << std::fixed << std::setprecision(1)
                  << (sum.planned ? 100.0 * sum.pass / sum.planned : 0.0) << " % | "
                  << (failures.empty() ? "-" : failures) << " | " << sum.retreats << " | " << sum.shakeAdjusted
                  << " | " << std::setprecision(2) << 1e3 * sum.postCpuSum / std::max(1, sum.planned) << " |\n";
        std::cout.unsetf(std::ios::floatfield);
    }
    std::cout << "\nper scorer:";
    for (const auto &kv : perScorer)
        std::cout << " " << kv.first << " " << kv.second.second << "/" << kv.second.first << " ("
                  << std::setprecision(3) << (kv.second.first ? 100.0 * kv.second.second / kv.second.first : 0.0)
                  << " %)";
    std::cout << "\ntotal: " << totalPass << "/" << totalPlanned << " pass ("
              << (totalPlanned ? 100.0 * totalPass / totalPlanned : 0.0) << " %), mean CPU per validation "
              << (totalPlanned ? totalCpu / totalPlanned : 0.0) << " s\n";
    std::cout << "\nby preshape and planned contact count:";
    for (const auto &kv : byGraspType)
        std::cout << "\n  spread " << kv.first.first << " deg, " << kv.first.second << " contacts: " << kv.second.second
                  << "/" << kv.second.first << " pass";
    std::cout << "\n\nby approach rule:";
    for (const auto &kv : byRule)
        std::cout << "\n  " << kv.first << ": " << kv.second.second << "/" << kv.second.first << " pass";
    std::cout << "\n";
    if (!allReasons.empty())
    {
        std::cout << "\nfailures:\n";
        for (const auto &kv : allReasons)
            std::cout << "  " << kv.second << " x " << kv.first << "\n";
    }
    return 0;
}

int main(int argc, char **argv)
{
    try
    {
        return run(argc, argv);
    }
    catch (const std::exception &e)
    {
        // bad option values (the library's ompl_grasp::Error names the field), unknown scenes or scorers
        std::cerr << "physics_rate: " << e.what() << "\n";
        return 2;
    }
}
