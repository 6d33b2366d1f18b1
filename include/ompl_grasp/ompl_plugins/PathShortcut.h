/* ompl_grasp: shortcutting of joint-space paths for execution time (not length). */
#ifndef OMPL_GRASP_OMPL_PLUGINS_PATH_SHORTCUT_H
#define OMPL_GRASP_OMPL_PLUGINS_PATH_SHORTCUT_H

#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/ompl_plugins/TimeParameterization.h"

namespace ompl_grasp
{
    /** \brief Sum of segmentDuration() over a polyline: the TrajectoryBuilder duration of the path when every
        interior waypoint is a real corner (the usual case after simplification). */
    double polylineDuration(const std::vector<ArmVector> &waypoints, const TrajectoryLimits &limits);

    /** \brief Options of shortcutForDuration(). */
    struct DurationShortcutOptions
    {
        /** \brief Random shortcut attempts (>= 0). */
        int attempts = 150;
        /** \brief A shortcut is taken only if it saves more than this (s, >= 0). */
        double minGain = 1e-4;
        /** \brief Minimise blendedPathDuration() (the duration with every corner blended, CornerBlending)
            instead of the rest-to-rest polylineDuration(). */
        bool blended = false;
    };

    /** \brief Shorten a joint-space path for execution time: repeatedly pick two random points on the polyline
        (on segments i <= j, uniform in the segment parameter), and replace the part between them by the straight
        motion when si->checkMotion() accepts it and polylineDuration() (or, with options.blended,
        blendedPathDuration()) drops by more than options.minGain. Also
        tries to drop each interior waypoint. The end points are kept exactly; every new waypoint lies on the
        input path (so it is valid), every new segment passed checkMotion(). Unlike OMPL's PathSimplifier
        (which shortens the state-space length) this minimises the rest-to-rest duration at the joints'
        velocity and acceleration limits, which prefers fewer corners and moves of the fast joints.
        Randomness from \a rng: same seed, same result. Throws ompl_grasp::Error for invalid limits or options
        and for non-finite waypoints. Paths of fewer than 3 waypoints are returned unchanged. */
    std::vector<ArmVector> shortcutForDuration(const ompl::base::SpaceInformationPtr &si,
                                               const std::vector<ArmVector> &waypoints,
                                               const TrajectoryLimits &limits, ompl::RNG &rng,
                                               const DurationShortcutOptions &options = {});
}  // namespace ompl_grasp

#endif
