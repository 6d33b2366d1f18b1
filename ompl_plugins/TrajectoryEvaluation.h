/* ompl_grasp (private): evaluation of one trajectory piece, shared by TimeParameterization.cpp (sampling in
   TrajectoryBuilder::build) and Trajectory.cpp (Trajectory::sample*). */
#ifndef OMPL_GRASP_OMPL_PLUGINS_TRAJECTORY_EVALUATION_H
#define OMPL_GRASP_OMPL_PLUGINS_TRAJECTORY_EVALUATION_H

#include <Eigen/Core>

#include "ompl_grasp/ompl_plugins/TimeParameterization.h"

namespace ompl_grasp
{
    namespace detail
    {
        /** \brief State on one piece at time t (clamped into the piece). Null outputs are skipped. */
        void evaluatePiece(const TrajectoryPiece &p, double t, ArmVector *q, ArmVector *qd, Eigen::VectorXd *hand);
    }  // namespace detail
}  // namespace ompl_grasp

#endif
