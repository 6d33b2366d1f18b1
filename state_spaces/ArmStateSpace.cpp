#include "ompl_grasp/state_spaces/ArmStateSpace.h"

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    ArmStateSpace::ArmStateSpace(RobotModelPtr model) : ompl::base::RealVectorStateSpace(kArmDof), model_(std::move(model))
    {
        if (!model_)
            throwError("ArmStateSpace: null robot model");
        setName("Arm" + model_->name());
        ompl::base::RealVectorBounds bounds(kArmDof);
        for (int i = 0; i < kArmDof; ++i)
        {
            bounds.setLow(i, model_->armLower()[i]);
            bounds.setHigh(i, model_->armUpper()[i]);
            setDimensionName(i, model_->armJointNames()[i]);
        }
        setBounds(bounds);
    }
}  // namespace ompl_grasp
