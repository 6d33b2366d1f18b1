// ompl_grasp_conveyor: sort a seeded stream of objects from a moving belt into the bins of their categories (issue 16).
//
//   ompl_grasp_conveyor --robot URDF --scene YAML --belt-speed V --objects N --seed S [--json FILE] [--html FILE]
//                       [--time SEC]
//                       [--planner NAME] [--carry-scale VEL[,ACC]] [--max-carry-speed V] [--return-to-ready]
//                       [--modelled-attempt-time SEC] [--spacing MIN,MAX] [--meshes] [--validate-physics]
//
// Each object enters at the belt's upstream end (the scene's ompl_grasp.conveyor), is identified from its geometry
// (ObjectAbstractor), intercepted on the move (planInterception), carried with the object attached to the hand to
// the bin of its category (scene objects bin_<category>), released, and the arm returns to its ready pose.
// With --validate-physics every pick is replayed in MuJoCo (ConveyorPhysics.cpp) and only objects that come to rest in
// the bin of their true category count as sorted.
// Exit code: 0 the run finished (whatever was missed is reported), 2 bad input (message on stderr naming the option or
// field; --validate-physics in a build without MuJoCo). See docs/CLI.md "ompl_grasp_conveyor".
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

#include "tools/CommonOptions.h"
#include "tools/Conveyor.h"
#include "tools/JsonWriter.h"
#include "tools/Physics.h"

#if defined(OMPL_GRASP_HAVE_HTML_REPORT) && __has_include("tools/HtmlReport.h")
#include "tools/HtmlReport.h"
#define OMPL_GRASP_CONVEYOR_HTML 1
#endif

using namespace ompl_grasp;

namespace
{
    /** A whole string as a finite or non-finite double; throws Error naming \a option when it is not a number. */
    double parseNumber(const std::string &text, const std::string &option)
    {
        char *end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end == text.c_str() || *end != '\0')
            throwError(option, ": expected a number, got '", text, "'");
        return v;
    }
}  // namespace

int main(int argc, char **argv)
{
    CLI::App app{"ompl_grasp_conveyor: sort a stream of objects from a moving belt into bins by category (docs/CLI.md)"};
    tools::ConveyorOptions opt;
    std::string beltSpeed, jsonPath, htmlPath, spacing, carryScale;
    unsigned int seed = 1;
    bool validatePhysics = false, verbose = false;
    app.add_option("--robot", opt.robot, "robot URDF (hand description beside it, docs/ROBOT.md)")->required();
    app.add_option("--scene", opt.scene, "scene YAML with an ompl_grasp.conveyor block and bin_<category> objects")
        ->required();
    app.add_option("--belt-speed", beltSpeed, "belt speed V (m/s, 0 < V <= 2)")->required();
    app.add_option("--objects", opt.stream.count, "objects in the stream (1 .. 10000)")->required();
    app.add_option("--seed", seed, "random seed (>= 1): the stream, the identification and the planners")->required();
    app.add_option("--json", jsonPath, "write the run as JSON (docs/CLI.md)");
    app.add_option("--html", htmlPath, "write the run as an animated 3D page (self-contained HTML, three.js)");
    app.add_option("--planner", opt.planner,
                   "interception planner (default RRTConnect; BiGraspRRT, GraspRRT, RRT, RRTstar, PRM, KPIECE1, BiTRRT)");
    app.add_option("--time", opt.timeLimit, "wall-time limit of each interception (s, default 5)");
    app.add_option("--modelled-attempt-time", opt.modelledAttemptTime,
                   "SEC > 0: every interception attempt and every carry / return plan counts SEC s on the run's clock "
                   "(reproducible runs; default: measured wall time)");
    app.add_option("--spacing", spacing, "MIN,MAX: centre spacing of consecutive objects along the belt (m, default 0.5,1.0)");
    app.add_option("--carry-scale", carryScale,
                   "VEL[,ACC]: the carry (object in the hand) at these fractions (0, 1] of the velocity and acceleration "
                   "limits (default 1,1; ACC defaults to VEL)");
    app.add_option("--max-carry-speed", opt.maxCarrySpeed,
                   "m/s: the held object no faster than this in the carry (default 0: no limit)");
    app.add_flag("--return-to-ready", opt.returnToReady,
                 "the arm returns to its ready pose after every release (default: from the bin to the next object)");
    app.add_flag("--meshes", opt.stream.meshes,
                 "a quarter of the objects are the bundled meshes (scanned can, soap, bottle, mug; scenes/objects/)");
    app.add_flag("--validate-physics", validatePhysics,
                 "replay every pick in MuJoCo (the belt moving, the object at its true shape): sorted counts only "
                 "objects that come to rest in the right bin");
    app.add_flag("--verbose", verbose, "show OMPL's informational messages");
    const int parsed = tools::parseCommandLine(app, argc, argv);
    if (parsed >= 0)
        return parsed;

#ifndef OMPL_GRASP_CONVEYOR_HTML
    if (!htmlPath.empty())
    {
        std::cerr << "error: --html: not available in this build\n";
        return 2;
    }
#endif
    tools::ConveyorReport report;
    try
    {
        if (validatePhysics && !tools::physicsAvailable())
            throwError(tools::physicsUnavailableMessage());
        opt.validatePhysics = validatePhysics;
        opt.keepMotion = !htmlPath.empty();
        if (seed == 0)
            throwError("--seed must be >= 1 (OMPL cannot use seed 0)");
        opt.beltSpeed = parseNumber(beltSpeed, "--belt-speed");
        if (!std::isfinite(opt.beltSpeed) || !(opt.beltSpeed > 0.0) || opt.beltSpeed > kMaxTargetSpeed)
            throwError("--belt-speed: expected a finite speed in (0, ", kMaxTargetSpeed, "] m/s, got ", beltSpeed);
        if (opt.stream.count <= 0 || opt.stream.count > tools::kMaxConveyorObjects)
            throwError("--objects: expected 1 to ", tools::kMaxConveyorObjects, " objects, got ", opt.stream.count);
        if (!spacing.empty())
        {
            const auto comma = spacing.find(',');
            if (comma == std::string::npos)
                throwError("--spacing: expected MIN,MAX (m), got '", spacing, "'");
            opt.stream.minSpacing = parseNumber(spacing.substr(0, comma), "--spacing");
            opt.stream.maxSpacing = parseNumber(spacing.substr(comma + 1), "--spacing");
        }
        if (!carryScale.empty())
        {
            const auto comma = carryScale.find(',');
            opt.carryVelocityScale = parseNumber(carryScale.substr(0, comma), "--carry-scale");
            opt.carryAccelerationScale = comma == std::string::npos
                                             ? opt.carryVelocityScale
                                             : parseNumber(carryScale.substr(comma + 1), "--carry-scale");
        }
        if (!(opt.stream.minSpacing > 0.0) || !(opt.stream.maxSpacing >= opt.stream.minSpacing) ||
            !std::isfinite(opt.stream.maxSpacing) || opt.stream.maxSpacing > 100.0)
            throwError("--spacing: expected 0 < MIN <= MAX <= 100 (m), got '", spacing, "'");
        opt.stream.meshDir = std::string(OMPL_GRASP_DATA_DIR) + "/scenes/objects";
        ompl::RNG::setSeed(seed);  // before anything random exists
        ompl::msg::setLogLevel(verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_NONE);
        report = tools::runConveyor(opt);
    }
    catch (const Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
    std::cout << tools::conveyorSummary(report);
    if (!jsonPath.empty())
    {
        try
        {
            tools::writeTextFile(jsonPath, tools::conveyorJson(report));
            std::cout << "wrote " << jsonPath << "\n";
        }
        catch (const Error &e)
        {
            std::cerr << "error: " << e.what() << "\n";
            return 2;
        }
    }
#ifdef OMPL_GRASP_CONVEYOR_HTML
    if (!htmlPath.empty())
    {
        try
        {
            tools::writeHtmlReport(tools::conveyorAnimation(report), htmlPath);
            std::cout << "wrote " << htmlPath << "\n";
        }
        catch (const Error &e)
        {
            std::cerr << "error: " << e.what() << "\n";
            return 2;
        }
    }
#endif
    return 0;
}
