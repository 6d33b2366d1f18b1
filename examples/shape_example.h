/* ompl_grasp examples: what every shape_*.cpp example does the same way (load the robot and a bundled per-shape
   scene, plan with a planner, report the grasp), so that each example file shows only what is special about its
   shape and planner. */
#ifndef OMPL_GRASP_EXAMPLES_SHAPE_EXAMPLE_H
#define OMPL_GRASP_EXAMPLES_SHAPE_EXAMPLE_H

#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <utility>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

namespace ompl_grasp
{
    namespace examples
    {
        /** \brief One shape example: scene, planner, time limit and what it prints about the grasp. */
        struct ShapeExample
        {
            ShapeExample(std::string shapeName, std::string sceneFile)
              : name(std::move(shapeName)), scene(std::move(sceneFile))
            {
            }

            std::string name;        ///< shape name used in messages ("cylinder")
            std::string scene;       ///< file under scenes/ ("shape_cylinder.yaml"); target, base and start from it
            double timeLimit = 5.0;  ///< s per query
            int queries = 1;         ///< queries in a row; GraspProblem::clear() between them
            /** \brief The planner on the problem's space (empty: BiGraspRRT with its defaults). */
            std::function<ompl::base::PlannerPtr(const ompl::base::SpaceInformationPtr &)> planner;
            /** \brief Print the grasp of query \a query (1-based); return false to make the example fail
                (exit 1). Empty: the example succeeds when the grasp is in force closure. */
            std::function<bool(GraspProblem &, const GraspResult &, int query)> report;
        };

        /** \brief Run \a example: argv[1] (default OMPL_GRASP_DATA_DIR) is the source directory holding robots/
            and scenes/; ompl::RNG seed 1 (same run every time); OMPL messages from warnings up. Each query solves
            for at most example.timeLimit s. Returns the exit code: 0 every query found a grasp that report()
            accepted, 1 one did not (the reason is printed on stderr), 2 bad input (ompl_grasp::Error). */
        inline int runShapeExample(int argc, char **argv, const ShapeExample &example)
        {
            const std::string root = argc > 1 ? argv[1] : OMPL_GRASP_DATA_DIR;
            ompl::RNG::setSeed(1);  // before anything random is created: same seed, same grasp
            ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
            try
            {
                GraspProblem::Config cfg;
                cfg.robot = root + "/robots/wam7_bh280.urdf";
                cfg.scene = root + "/scenes/" + example.scene;
                GraspProblem problem(cfg);
                auto &ss = problem.simpleSetup();
                ss.setPlanner(example.planner ? example.planner(problem.spaceInformation()) :
                                                std::make_shared<BiGraspRRT>(problem.spaceInformation()));
                for (int query = 1; query <= example.queries; ++query)
                {
                    if (query > 1)
                        problem.clear();  // forget the grasps and the solution: the next query starts afresh
                    const bool solved = ss.solve(example.timeLimit) && ss.haveExactSolutionPath();
                    const GraspResult grasp = problem.graspResult();
                    if (!solved || !grasp.valid)
                    {
                        std::cerr << example.name << ": query " << query << ": no grasp found: " << grasp.reason
                                  << "\n";
                        return 1;
                    }
                    if (example.report ? !example.report(problem, grasp, query) : !grasp.forceClosure)
                        return 1;
                }
                return 0;
            }
            catch (const Error &e)
            {
                std::cerr << "error: " << e.what() << "\n";
                return 2;
            }
        }
    }  // namespace examples
}  // namespace ompl_grasp

#endif
