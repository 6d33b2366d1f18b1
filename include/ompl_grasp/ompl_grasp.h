/* ompl_grasp umbrella header: everything a user needs. */
#ifndef OMPL_GRASP_OMPL_GRASP_H
#define OMPL_GRASP_OMPL_GRASP_H

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/ApproachRules.h"
#include "ompl_grasp/goals/GraspGoalRegion.h"
#include "ompl_grasp/goals/GraspTarget.h"
#include "ompl_grasp/goals/ObjectAbstraction.h"
#include "ompl_grasp/goals/PostGraspMotion.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"
#include "ompl_grasp/ompl_plugins/GraspProblem.h"
#include "ompl_grasp/ompl_plugins/GraspRRT.h"
#include "ompl_grasp/ompl_plugins/PathShortcut.h"
#include "ompl_grasp/ompl_plugins/TimeOptimal.h"
#include "ompl_grasp/ompl_plugins/TimeParameterization.h"
#include "ompl_grasp/ompl_plugins/TrajectoryCertification.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/state_spaces/RobotModel.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"
#include "ompl_grasp/validity/AttachedObject.h"
#include "ompl_grasp/validity/BarrettHand.h"
#include "ompl_grasp/validity/CertifiedMotionValidator.h"
#include "ompl_grasp/validity/GraspScorer.h"
#include "ompl_grasp/validity/GraspValidityChecker.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/Scene.h"
#include "ompl_grasp/validity/Shape.h"
#include "ompl_grasp/validity/grasp_quality.h"

#endif
