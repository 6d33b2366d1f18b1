/* ompl_grasp: planned and physically held grasps over object sizes, per primitive category (a program, not a test).

   For each category (sphere, ellipsoid, box, cylinder, capsule, cone, truncated_cone) and each of --steps sizes from
   the category's smallest to its largest size (docs/ROBOT.md, "Object sizes"), it puts the object on the table of
   a template scene (its bottom on the support's top surface, at the template target's x-y position), plans --runs
   grasps with BiGraspRRT and validates each returned grasp with validateGraspPhysics() (MuJoCo: approach, close,
   the planned post-grasp motion (GraspProblem::postGraspMotion: lift, retreat, raise), shake +-0.05 m at 1 Hz for
   2 s), then prints a Markdown table: planned / held per size.

   The size s of a category is the object's width across the closing fingers (m); the other dimensions follow it:
   sphere radius s/2; ellipsoid semi-axes (0.7 s, s/2, s/2), lying; box s x 1.5 s x 0.12 (standing); cylinder
   r s/2, h 0.12; capsule r s/2, cylindrical part 0.06; cone base r s/2, h 0.12; truncated cone base r s/2, top
   r 0.55 s/2, h 0.12 (all upright).

   Usage: size_sweep [--categories a,b,...] [--steps N] [--runs N] [--time SECONDS] [--seed S] [--scorer NAME]
                     [--range CATEGORY:MIN:MAX ...] [--template YAML] [--target ID] [--support ID]
                     [--base X Y Z YAW] [--lift-check M] [--opening-margin M] [--circle-fallback N] [--no-physics] [--keep-scenes DIR]
                     [--vertical-lift] [--backdrivable-fingers] [--unsynchronised-close] [--verbose]
   --backdrivable-fingers validates with PhysicsOptions::nonBackdrivableFingers = false (fingers that yield),
   --unsynchronised-close with PhysicsOptions::synchronisedClose = false (every finger at closeSpeed from the start);
   --lift-check sets GraspGoalOptions::liftCheckHeight (the planner's lift check; the physics check shakes +-0.05 m
   about the pose after the post-grasp motion); --vertical-lift validates with a plain 0.1 m vertical lift instead of
   the planned post-grasp motion (what the sweep did until 2026-12-21); --opening-margin GraspGoalOptions::openingMargin (m), --circle-fallback
   GraspGoalOptions::circleFallbackAttempts. Defaults: every category, 6 steps, 10 runs, 5 s, seed 1, epsilon, the ranges of docs/ROBOT.md, the template
   scenes/motion_bench_maker/table.yaml with target Can1 on table_top, base (0.1, 0, 0.45, 0) (issue 20's table
   set-up; the template's own base with --base scene). OMPL's RNG is seeded once: the program is deterministic for
   given arguments. */

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/validity/PhysicsValidation.h"
#include "ompl_grasp/validity/Scene.h"

namespace
{
    using ompl_grasp::ShapeSpec;
    using ompl_grasp::ShapeType;

    struct Category
    {
        std::string name;
        double minSize, maxSize;  ///< m, the documented range (docs/ROBOT.md)
    };

    /** The documented size ranges (object width across the closing fingers, m); keep in sync with docs/ROBOT.md. */
    std::vector<Category> defaultCategories()
    {
        return {{"sphere", 0.055, 0.075},  {"ellipsoid", 0.055, 0.075}, {"box", 0.02, 0.075},
                {"cylinder", 0.045, 0.075}, {"capsule", 0.02, 0.075},   {"cone", 0.04, 0.075},
                {"truncated_cone", 0.045, 0.085}};
    }

    /** The object of \a category at size \a s (see the file comment) and the height of its origin above its bottom. */
    ShapeSpec shapeFor(const std::string &category, double s, double &originHeight)
    {
        ShapeSpec spec;
        const double r = 0.5 * s;
        if (category == "sphere")
        {
            spec.type = ShapeType::Sphere;
            spec.dimensions = {r};
            originHeight = r;
        }
        else if (category == "ellipsoid")
        {
            spec.type = ShapeType::Ellipsoid;
            spec.dimensions = {1.4 * r, r, r};
            originHeight = r;
        }
        else if (category == "box")
        {
            spec.type = ShapeType::Box;
            spec.dimensions = {s, 1.5 * s, 0.12};
            originHeight = 0.06;
        }
        else if (category == "cylinder")
        {
            spec.type = ShapeType::Cylinder;
            spec.dimensions = {0.12, r};
            originHeight = 0.06;
        }
        else if (category == "capsule")
        {
            spec.type = ShapeType::Capsule;
            spec.dimensions = {0.06, r};
            originHeight = 0.03 + r;
        }
        else if (category == "cone")
        {
            spec.type = ShapeType::Cone;
            spec.dimensions = {0.12, r};
            originHeight = 0.06;
        }
        else if (category == "truncated_cone")
        {
            spec.type = ShapeType::TruncatedCone;
            spec.dimensions = {0.12, r, 0.55 * r};
            originHeight = 0.06;
        }
        else
            ompl_grasp::throwError("unknown category '", category,
                                   "' (sphere, ellipsoid, box, cylinder, capsule, cone, truncated_cone)");
        return spec;
    }

    std::string describe(const ShapeSpec &spec)
    {
        std::ostringstream os;
        os << ompl_grasp::shapeTypeName(spec.type);
        for (double d : spec.dimensions)
            os << " " << std::setprecision(3) << d;
        return os.str();
    }

    std::vector<std::string> splitList(const std::string &s, char sep = ',')
    {
        std::vector<std::string> out;
        std::stringstream ss(s);
        std::string item;
        while (std::getline(ss, item, sep))
            if (!item.empty())
                out.push_back(item);
        return out;
    }

    [[noreturn]] void badArgument(const std::string &option, const std::string &value, const char *expected)
    {
        std::cerr << "size_sweep: " << option << ": expected " << expected << ", got '" << value << "'\n";
        std::exit(2);
    }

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

    /** The failure reason without numbers, for grouping. */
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

    struct Cell
    {
        std::string dims;
        int runs = 0, planned = 0, held = 0;
        double planSeconds = 0.0;
        std::map<std::string, int> failures;
    };
}  // namespace

int run(int argc, char **argv)
{
    int steps = 6, runs = 10;
    double planTime = 5.0, liftCheck = -1.0, openingMargin = -1.0;
    int circleFallback = -1;
    unsigned long seed = 1;
    bool physics = true, verbose = false, sceneBase = false, verticalLift = false, backdrivable = false,
         unsynchronised = false;
    std::string scorer = "epsilon", keepDir;
    const std::string root = OMPL_GRASP_SOURCE_DIR;
    std::string templatePath = root + "/scenes/motion_bench_maker/table.yaml", target = "Can1", support = "table_top";
    ompl_grasp::BasePose base{0.1, 0.0, 0.45, 0.0};
    std::vector<Category> categories = defaultCategories();
    std::vector<std::string> selected;
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc)
            {
                std::cerr << "size_sweep: " << a << " needs a value\n";
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--categories")
            selected = splitList(next());
        else if (a == "--steps")
            steps = static_cast<int>(intArg(a, next()));
        else if (a == "--runs")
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
        else if (a == "--scorer")
            scorer = next();
        else if (a == "--range")
        {
            const std::string v = next();
            const std::vector<std::string> f = splitList(v, ':');
            if (f.size() != 3)
                badArgument(a, v, "CATEGORY:MIN:MAX");
            bool found = false;
            for (Category &c : categories)
                if (c.name == f[0])
                {
                    c.minSize = doubleArg(a, f[1]);
                    c.maxSize = doubleArg(a, f[2]);
                    found = true;
                }
            if (!found)
                badArgument(a, v, "a known category");
        }
        else if (a == "--template")
            templatePath = next();
        else if (a == "--target")
            target = next();
        else if (a == "--support")
            support = next();
        else if (a == "--base")
        {
            const std::string x = next();
            if (x == "scene")
                sceneBase = true;
            else
            {
                base.x = doubleArg(a, x);
                base.y = doubleArg(a, next());
                base.z = doubleArg(a, next());
                base.yaw = doubleArg(a, next());
            }
        }
        else if (a == "--lift-check")
            liftCheck = doubleArg(a, next());
        else if (a == "--opening-margin")
        {
            const std::string v = next();
            openingMargin = doubleArg(a, v);
            if (!(openingMargin >= 0.0) || !std::isfinite(openingMargin))
                badArgument(a, v, "a finite margin >= 0 (m)");
        }
        else if (a == "--circle-fallback")
        {
            const std::string v = next();
            const long n = intArg(a, v);
            if (n < 0 || n > 1000000)
                badArgument(a, v, "an attempt count in [0, 1000000]");
            circleFallback = static_cast<int>(n);
        }
        else if (a == "--no-physics")
            physics = false;
        else if (a == "--vertical-lift")
            verticalLift = true;
        else if (a == "--backdrivable-fingers")
            backdrivable = true;
        else if (a == "--unsynchronised-close")
            unsynchronised = true;
        else if (a == "--keep-scenes")
            keepDir = next();
        else if (a == "--verbose")
            verbose = true;
        else
        {
            std::cerr << "usage: size_sweep [--categories a,b] [--steps N] [--runs N] [--time S] [--seed S] "
                         "[--scorer NAME] [--range CATEGORY:MIN:MAX] [--template YAML] [--target ID] [--support ID] "
                         "[--base X Y Z YAW | --base scene] [--lift-check M] [--opening-margin M] [--circle-fallback N] [--no-physics] [--keep-scenes DIR] [--vertical-lift] [--backdrivable-fingers] [--unsynchronised-close] [--verbose]\n";
            return 2;
        }
    }
    if (steps < 1)
        badArgument("--steps", std::to_string(steps), "a count >= 1");
    if (runs < 1)
        badArgument("--runs", std::to_string(runs), "a count >= 1");
    if (!(planTime > 0.0))
        badArgument("--time", std::to_string(planTime), "a time > 0 (s)");
    if (!selected.empty())
    {
        std::vector<Category> keep;
        for (const std::string &name : selected)
        {
            bool found = false;
            for (const Category &c : categories)
                if (c.name == name)
                {
                    keep.push_back(c);
                    found = true;
                }
            if (!found)
                badArgument("--categories", name, "a known category");
        }
        categories = keep;
    }
    for (const Category &c : categories)
        if (!(c.minSize > 0.0) || c.maxSize < c.minSize)
            badArgument("--range", c.name, "0 < MIN <= MAX");

    // the template: the target's x-y position, the support's top surface
    const ompl_grasp::Scene tmpl = ompl_grasp::loadScene(templatePath);
    const ompl_grasp::SceneObject &targetObject = tmpl.object(target);
    const ompl_grasp::SceneObject &supportObject = tmpl.object(support);
    if (targetObject.primitives.size() != 1 || supportObject.primitives.size() != 1)
        ompl_grasp::throwError("size_sweep: target and support must be single primitives");
    const Eigen::Vector3d p_target = targetObject.primitives[0].X_WS.translation();
    const ompl_grasp::ScenePrimitive &sp = supportObject.primitives[0];
    const double supportTop =
        sp.X_WS.translation().z() + (sp.X_WS.linear().cwiseAbs() * ompl_grasp::shapeHalfExtents(sp.shape)).z();
    if (sceneBase && !tmpl.basePose)
        ompl_grasp::throwError("size_sweep: --base scene: ", templatePath, " has no base_pose");
    if (sceneBase)
        base = *tmpl.basePose;

    const std::filesystem::path dir =
        keepDir.empty() ? std::filesystem::temp_directory_path() / ("ompl_grasp_size_sweep_" + std::to_string(::getpid()))
                        : std::filesystem::path(keepDir);
    std::filesystem::create_directories(dir);

    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    std::cout << "# size_sweep: " << runs << " BiGraspRRT runs (" << planTime << " s each, scorer " << scorer
              << ") per size, " << steps << " sizes per category, seed " << seed << "; template " << templatePath
              << " (target " << target << " on " << support << ", top z " << supportTop << "), base (" << base.x << ", "
              << base.y << ", " << base.z << ", " << base.yaw << ")" << (physics ? "" : ", no physics");
    if (liftCheck >= 0.0)
        std::cout << ", lift check " << liftCheck << " m";
    if (backdrivable)
        std::cout << ", backdrivable fingers";
    if (unsynchronised)
        std::cout << ", unsynchronised close";
    std::cout << "\n";
    std::map<std::string, std::vector<std::pair<double, Cell>>> table;
    std::map<std::string, std::pair<int, int>> byRule;  // rule -> (planned, held)
    for (const Category &cat : categories)
        for (int k = 0; k < steps; ++k)
        {
            const double s =
                steps == 1 ? cat.maxSize : cat.minSize + (cat.maxSize - cat.minSize) * k / static_cast<double>(steps - 1);
            double originHeight = 0.0;
            ompl_grasp::Scene scene = tmpl;
            ompl_grasp::ScenePrimitive prim;
            prim.shape = shapeFor(cat.name, s, originHeight);
            prim.X_WS = Eigen::Isometry3d::Identity();
            // 0.5 mm above the support: resting on it, not sunk into it
            prim.X_WS.translation() = Eigen::Vector3d(p_target.x(), p_target.y(), supportTop + originHeight + 5e-4);
            for (ompl_grasp::SceneObject &o : scene.objects)
                if (o.id == target)
                    o.primitives = {prim};
            scene.basePose = base;
            scene.target = target;
            std::ostringstream name;
            name << cat.name << "_" << std::fixed << std::setprecision(4) << s << ".yaml";
            const std::string path = (dir / name.str()).string();
            {
                std::ofstream out(path);
                out << "# size_sweep: " << describe(prim.shape) << " on " << templatePath << "\n"
                    << ompl_grasp::sceneToYaml(scene);
                if (!out)
                    ompl_grasp::throwError("size_sweep: cannot write ", path);
            }
            Cell cell;
            cell.dims = describe(prim.shape);
            for (int r = 0; r < runs; ++r)
            {
                ++cell.runs;
                ompl_grasp::GraspProblem::Config cfg;
                cfg.robot = root + "/robots/wam7_bh280.urdf";
                cfg.scene = path;
                cfg.goal.scorer = scorer;
                if (liftCheck >= 0.0)
                    cfg.goal.liftCheckHeight = liftCheck;
                if (openingMargin >= 0.0)
                    cfg.goal.openingMargin = openingMargin;
                if (circleFallback >= 0)
                    cfg.goal.circleFallbackAttempts = circleFallback;
                ompl_grasp::GraspProblem problem(cfg);
                auto planner = std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation());
                planner->setScorer(scorer);
                problem.simpleSetup().setPlanner(planner);
                const auto status = problem.simpleSetup().solve(planTime);
                cell.planSeconds += problem.simpleSetup().getLastPlanComputationTime();
                const ompl_grasp::GraspResult g = problem.graspResult();
                if (status != ompl::base::PlannerStatus::EXACT_SOLUTION || !g.valid)
                {
                    ++cell.failures["no grasp: " + reasonClass(g.reason)];
                    if (verbose)
                        std::cout << cell.dims << " run " << r << ": no grasp (" << g.reason << ")\n";
                    continue;
                }
                ++cell.planned;
                std::string ruleName = "unknown rule", links;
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
                bool pass = true;
                std::string why;
                if (physics)
                {
                    ompl_grasp::PhysicsMotion motion;
                    ompl_grasp::PhysicsOptions physicsOptions;
                    physicsOptions.nonBackdrivableFingers = !backdrivable;
                    physicsOptions.synchronisedClose = !unsynchronised;
                    const ompl_grasp::PostGraspMotion post = problem.postGraspMotion(g);
                    if (post.ok && !verticalLift)
                        motion.postGrasp = {{"lift", post.lift}, {"retreat", post.retreat}, {"raise", post.raise}};
                    const ompl_grasp::PhysicsResult pr = ompl_grasp::validateGraspPhysics(
                        *problem.robotModel(), problem.scene().objects, problem.config().target, g.preGraspState,
                        g.graspState, g.preshape, g.handJoints, motion, physicsOptions);
                    pass = pr.pass;
                    why = pr.reason;
                }
                auto &ruleCount = byRule[cat.name + " " + ruleName];
                ++ruleCount.first;
                if (pass)
                {
                    ++cell.held;
                    ++ruleCount.second;
                }
                else
                    ++cell.failures[reasonClass(why)];
                if (verbose)
                {
                    const ompl_grasp::GraspGoalStatistics st = problem.goalRegion()->statistics();
                    std::cout << cell.dims << " run " << r << ": " << (pass ? "HELD" : "FAIL") << " after "
                              << st.attempts << " attempts (blocked " << st.handBlocked << ", IK " << st.ikFailed
                              << ", arm " << st.armInCollision << ", rejected " << st.graspRejected << ", pre-grasp "
                              << st.preGraspFailed << ", lift " << st.liftFailed << "; last: " << st.lastRejection
                              << "), rule " << ruleName
                              << ", spread " << std::setprecision(3) << g.spread << ", approach "
                              << g.X_WG.linear().col(2).transpose() << ", contacts [" << links
                              << "], quality " << g.quality << (pass ? "" : " -- " + why);
                    std::ostringstream rep;
                    rep << std::setprecision(17) << "\n   replay";
                    for (int q = 0; q < ompl_grasp::kArmDof; ++q)
                        rep << " " << g.preGraspState[q];
                    for (int q = 0; q < ompl_grasp::kArmDof; ++q)
                        rep << " " << g.graspState[q];
                    for (int q = 0; q < g.preshape.size(); ++q)
                        rep << " " << g.preshape[q];
                    for (int q = 0; q < g.handJoints.size(); ++q)
                        rep << " " << g.handJoints[q];
                    std::cout << rep.str() << std::endl;
                }
            }
            table[cat.name].push_back({s, cell});
            if (verbose)
                std::cout << "## " << cell.dims << ": planned " << cell.planned << "/" << cell.runs << ", held "
                          << cell.held << std::endl;
        }

    std::cout << "\n| category | size (m) | object | planned | held | held / runs | mean plan s | failures |\n"
              << "|---|---|---|---|---|---|---|---|\n";
    int totalRuns = 0, totalPlanned = 0, totalHeld = 0;
    for (const Category &cat : categories)
        for (const auto &entry : table[cat.name])
        {
            const Cell &c = entry.second;
            totalRuns += c.runs;
            totalPlanned += c.planned;
            totalHeld += c.held;
            std::ostringstream fails;
            for (const auto &kv : c.failures)
                fails << (fails.tellp() > 0 ? "; " : "") << kv.second << " x " << kv.first;
            std::cout << "| " << cat.name << " | " << std::fixed << std::setprecision(4) << entry.first << " | "
                      << c.dims << " | " << c.planned << "/" << c.runs << " | " << c.held << "/" << c.planned << " | "
                      << std::setprecision(0) << 100.0 * c.held / c.runs << " % | " << std::setprecision(3)
                      << c.planSeconds / c.runs << " | " << fails.str() << " |\n";
            std::cout.unsetf(std::ios::floatfield);
        }
    std::cout << "\ntotal: planned " << totalPlanned << "/" << totalRuns << ", held " << totalHeld << "/" << totalRuns
              << "\n\nby approach rule (held / planned):";
    for (const auto &kv : byRule)
        std::cout << "\n  " << kv.first << ": " << kv.second.second << "/" << kv.second.first;
    std::cout << "\n";
    if (keepDir.empty())
        std::filesystem::remove_all(dir);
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
        std::cerr << "size_sweep: " << e.what() << "\n";
        return 2;
    }
}
