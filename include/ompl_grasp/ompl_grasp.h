/* ompl_grasp umbrella header: everything a user needs. */
#ifndef OMPL_GRASP_OMPL_GRASP_H
#define OMPL_GRASP_OMPL_GRASP_H

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/state_spaces/RobotModel.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/Scene.h"
#include "ompl_grasp/validity/Shape.h"

#endif
