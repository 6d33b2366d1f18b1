#include "ompl_grasp/validity/ArmValidityChecker.h"

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"

namespace ompl_grasp
{
    ArmValidityChecker::ArmValidityChecker(const ompl::base::SpaceInformationPtr &si, CollisionScenePtr scene,
                                           const Eigen::VectorXd &qHand)
      : ompl::base::StateValidityChecker(si)
      , scene_(std::move(scene))
      , data_([s = scene_.get()] { return std::make_unique<CollisionData>(*s); })
    {
        if (!scene_)
            throwError("ArmValidityChecker: null collision scene");
        specs_.clearanceComputationType = ompl::base::StateValidityCheckerSpecs::EXACT;
        setHandConfiguration(qHand.size() == 0 ? scene_->robot()->openHand() : qHand);
    }

    void ArmValidityChecker::setHandConfiguration(const Eigen::VectorXd &qHand)
    {
        if (qHand.size() != scene_->robot()->handDof())
            throwError("ArmValidityChecker::setHandConfiguration: expected ", scene_->robot()->handDof(),
                       " hand values, got ", qHand.size());
        if (!qHand.allFinite())
            throwError("ArmValidityChecker::setHandConfiguration: hand values must be finite");
        qHand_ = qHand;
        variants_.clear();
    }

    void ArmValidityChecker::setHandVariants(const std::vector<Eigen::VectorXd> &variants)
    {
        for (const auto &v : variants)
            if (v.size() != scene_->robot()->handDof() || !v.allFinite())
                throwError("ArmValidityChecker::setHandVariants: expected ", scene_->robot()->handDof(),
                           " finite hand values, got ", v.size());
        variants_ = variants;
    }

    bool ArmValidityChecker::isValid(const ArmVector &q, CollisionReport *report) const
    {
        if (!scene_->robot()->withinArmLimits(q))
            return false;
        CollisionData &data = data_.local();
        // the hand vector is the same on every call: only the arm chain is recomputed
        updateRobotGeometryCached(*scene_, data, q, qHand_);
        if (inCollisionPlaced(*scene_, data, report))
            return false;
        for (const auto &v : variants_)
            if (handVariantInCollision(*scene_, data, v, report))
                return false;
        return true;
    }

    bool ArmValidityChecker::isValid(const ompl::base::State *state) const
    {
        ArmVector q;
        ArmStateSpace::copyToArm(state, q);
        return isValid(q, nullptr);
    }

    bool ArmValidityChecker::isValid(const ompl::base::State *state, double &dist) const
    {
        dist = clearance(state);
        return isValid(state);
    }

    double ArmValidityChecker::clearance(const ompl::base::State *state) const
    {
        ArmVector q;
        ArmStateSpace::copyToArm(state, q);
        return obstacleClearance(*scene_, data_.local(), q, qHand_);
    }
}  // namespace ompl_grasp
