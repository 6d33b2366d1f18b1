// ompl_grasp_plan: plan a grasp and the arm motion to it, print a summary, optionally write JSON / CSV / HTML.
//
//   ompl_grasp_plan --robot URDF --scene YAML [--target ID] [--base X Y Z YAW] [--start q1..q7]
//                   --planner NAME [--param key=value ...] --time SEC --seed N [--json FILE]
//                   [--trajectory FILE.csv] [--scorer epsilon|lp|harada] [--html FILE] [--validate-physics]
//
// Exit code: 0 grasp found, 1 no grasp found (the reason is printed), 2 bad input (message on stderr).
// See docs/CLI.md.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

#include "tools/JsonWriter.h"
#include "tools/PlanRunner.h"

#if defined(OMPL_GRASP_HAVE_HTML_REPORT) && __has_include("tools/HtmlReport.h")
#include "tools/HtmlReport.h"
#define OMPL_GRASP_PLAN_HTML 1
#endif

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    CLI::App app{"ompl_grasp_plan: plan a force-closure grasp with a BarrettHand on a WAM and the arm motion to it"};
    tools::PlanOptions opt;
    std::vector<double> base, start;
    std::vector<std::string> params;
    unsigned int seed = 1;
    std::string jsonPath, csvPath, htmlPath;
    bool physics = false, verbose = false;
    app.add_option("--robot", opt.robot, "robot URDF (e.g. robots/wam7_bh280.urdf)")->required();
    app.add_option("--scene", opt.scene, "scene YAML (MoveIt PlanningScene format, scenes/README.md)")->required();
    app.add_option("--target", opt.target, "object id to grasp (default: the scene's ompl_grasp.target)");
    app.add_option("--base", base, "robot base pose X Y Z (m) YAW (rad) (default: the scene's)")->expected(4);
    app.add_option("--start", start, "start joint values q1..q7 (rad) (default: the scene's)")->expected(7);
    app.add_option("--planner", opt.planner, "GraspRRT, BiGraspRRT, RRTConnect, RRT, RRTstar, PRM, KPIECE1, BiTRRT")
        ->required();
    app.add_option("--param", params, "planner parameter key=value (repeatable)");
    app.add_option("--time", opt.timeLimit, "planning time limit (s)")->required();
    app.add_option("--seed", seed, "random seed (>= 1)")->required();
    app.add_option("--json", jsonPath, "write the result as JSON (schema: docs/CLI.md)");
    app.add_option("--trajectory", csvPath, "write the executable trajectory as CSV (t, q1..q7, hand joints)");
    app.add_option("--scorer", opt.scorer, "grasp scorer: epsilon, lp or harada (default epsilon)");
    app.add_option("--html", htmlPath, "write an HTML report");
    app.add_flag("--validate-physics", physics, "check the grasp and lift in a physics simulation");
    app.add_flag("--verbose", verbose, "show OMPL's informational messages");
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::Success &e)
    {
        return app.exit(e);
    }
    catch (const CLI::ParseError &e)
    {
        app.exit(e);
        return 2;
    }

    if (!htmlPath.empty())
    {
#ifndef OMPL_GRASP_PLAN_HTML
        std::cerr << "--html: not available in this build\n";
        return 2;
#endif
    }
    if (physics)
    {
        std::cerr << "--validate-physics: not available\n";
        return 2;
    }
    if (seed == 0)
    {
        std::cerr << "error: --seed must be >= 1 (OMPL cannot use seed 0)\n";
        return 2;
    }
    // before anything random exists
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);

    tools::PlanRecord record;
    try
    {
        if (!base.empty())
            opt.basePose = BasePose{base[0], base[1], base[2], base[3]};
        if (!start.empty())
            opt.start = start;
        for (const std::string &p : params)
            opt.params.push_back(tools::parseKeyValue(p, "--param"));
        record = tools::runPlan(opt);
    }
    catch (const Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }

    std::cout << tools::summaryText(record);
    try
    {
        if (!jsonPath.empty())
        {
            tools::writeJsonFile(record, jsonPath);
            std::cout << "wrote " << jsonPath << "\n";
        }
        if (!csvPath.empty())
        {
            if (record.trajectory.points.empty())
                std::cout << "no trajectory: " << csvPath << " not written\n";
            else
            {
                tools::writeTextFile(csvPath, record.trajectory.toCsv(record.armJointNames, record.handJointNames));
                std::cout << "wrote " << csvPath << "\n";
            }
        }
#ifdef OMPL_GRASP_PLAN_HTML
        if (!htmlPath.empty())
        {
            tools::writeHtmlReport(record, htmlPath);
            std::cout << "wrote " << htmlPath << "\n";
        }
#endif
    }
    catch (const Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
    return record.success ? 0 : 1;
}
