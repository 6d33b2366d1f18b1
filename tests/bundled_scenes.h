/* Shared helpers for the tests that plan on the bundled scenes (goal region, planners). */
#ifndef OMPL_GRASP_TESTS_BUNDLED_SCENES_H
#define OMPL_GRASP_TESTS_BUNDLED_SCENES_H

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "test_common.h"

namespace ompl_grasp_test
{
    /** Every bundled scene (scenes/<name>.yaml), for INSTANTIATE_TEST_SUITE_P(..., ::testing::ValuesIn(...)). */
    inline const char *const kBundledScenes[] = {
        "motion_bench_maker/table", "motion_bench_maker/box", "motion_bench_maker/bookshelf_small",
        "shape_sphere",             "shape_ellipsoid",        "shape_box",
        "shape_cylinder",           "shape_capsule",          "shape_cone",
        "shape_truncated_cone"};

    /** The convex-polyhedron scenes (scripts/make_polyhedron_scenes.py), planned by their own tests. */
    inline const char *const kPolyhedronScenes[] = {"shape_hex_prism", "shape_wedge", "shape_pyramid_frustum",
                                                    "shape_random_hull"};

    /** GraspProblem configuration for the bundled robot and scenes/<scene>.yaml (defaults otherwise). */
    inline ompl_grasp::GraspProblem::Config sceneConfig(const std::string &scene)
    {
        ompl_grasp::GraspProblem::Config cfg;
        cfg.robot = robotUrdf();
        cfg.scene = sourcePath("scenes/" + scene + ".yaml");
        return cfg;
    }

    /** Write \a text to a file called \a name in this process's own directory under the test temp directory;
        returns its path. ctest runs each test as its own process, several at once, so a shared path would let one
        test read a file another is rewriting. */
    inline std::string writeTemp(const std::string &name, const std::string &text)
    {
        const std::string path = (processTempDir("ompl_grasp_test") / name).string();
        std::ofstream(path) << text;
        return path;
    }
}  // namespace ompl_grasp_test

#endif
