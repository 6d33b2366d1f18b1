#include "tools/JsonWriter.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "tools/PlanRunner.h"

namespace ompl_grasp
{
    namespace tools
    {
        namespace
        {
            using Json = nlohmann::ordered_json;

            template <typename V>
            Json vec(const V &v)
            {
                Json a = Json::array();
                for (Eigen::Index i = 0; i < v.size(); ++i)
                    a.push_back(v[i]);
                return a;
            }

            Json named(const std::vector<std::string> &names, const Eigen::VectorXd &values)
            {
                Json o = Json::object();
                for (std::size_t i = 0; i < names.size() && static_cast<Eigen::Index>(i) < values.size(); ++i)
                    o[names[i]] = values[static_cast<Eigen::Index>(i)];
                return o;
            }

            Json pose(const Eigen::Isometry3d &X)
            {
                const Eigen::Quaterniond q(X.linear());
                return Json{{"position", vec(Eigen::Vector3d(X.translation()))},
                            {"quaternion_xyzw", Json::array({q.x(), q.y(), q.z(), q.w()})}};
            }
        }  // namespace

        std::string planRecordToJson(const PlanRecord &r, int indent)
        {
            Json j;
            j["schema"] = "ompl_grasp_plan/1";
            j["robot"] = r.robot;
            j["scene"] = r.scene;
            j["target"] = r.target;
            j["planner"] = r.planner;
            j["seed"] = r.seed;
            j["time_limit"] = r.timeLimit;
            Json params = Json::object();
            for (const auto &kv : r.params)
                params[kv.first] = kv.second;
            j["params"] = params;

            j["success"] = r.success;
            j["reason"] = r.reason;
            j["plan_time"] = r.planTime;
            j["breakdown"] = Json{{"rrt", r.timeRrt},
                                  {"approach", r.timeApproach},
                                  {"scoring", r.timeScoring},
                                  {"ik", r.timeIk},
                                  {"certify", r.certifyTime},
                                  {"grasp_attempts", r.graspAttempts},
                                  {"goal_roots", r.goalRoots}};
            j["arm_joint_names"] = r.armJointNames;
            j["hand_joint_names"] = r.handJointNames;

            const bool haveGrasp = r.success;
            j["scorer"] = r.scorer;
            j["grasp_quality"] = haveGrasp ? Json(r.grasp.quality) : Json();
            j["force_closure"] = haveGrasp ? Json(r.grasp.forceClosure) : Json();
            j["form_closure_margin"] = haveGrasp ? Json(r.grasp.formClosureMargin) : Json();
            j["internal_force_margin"] = haveGrasp ? Json(r.grasp.internalForceMargin) : Json();
            j["spread"] = haveGrasp ? Json(r.grasp.spread) : Json();
            j["finger_opening"] = haveGrasp ? Json(r.grasp.fingerOpening) : Json();
            // arm vectors carry kArmDof entries; the robot's arm has armJointNames.size() of them
            const Eigen::Index armDof = r.armJointNames.empty() ? kArmDof : static_cast<Eigen::Index>(r.armJointNames.size());
            auto arm = [armDof](const ArmVector &q) { return vec(q.head(armDof)); };
            j["pre_grasp_state"] = haveGrasp ? arm(r.grasp.preGraspState) : Json();
            j["grasp_state"] = haveGrasp ? arm(r.grasp.graspState) : Json();
            j["X_WG"] = haveGrasp ? pose(r.grasp.X_WG) : Json();
            j["preshape"] = haveGrasp ? named(r.handJointNames, r.grasp.preshape) : Json();
            j["hand_joints"] = haveGrasp ? named(r.handJointNames, r.grasp.handJoints) : Json();
            Json contacts = Json::array();
            if (haveGrasp)
                for (const Contact &c : r.grasp.contacts)
                    contacts.push_back(Json{{"position", vec(c.position)},
                                            {"normal", vec(c.normal)},
                                            {"link", contactLinkName(r, c)},
                                            {"mu", c.mu}});
            j["contacts"] = contacts;

            Json path = Json::array();
            for (const ArmVector &q : r.path)
                path.push_back(arm(q));
            j["path"] = path;
            j["path_length"] = r.pathLength;
            j["raw_path_states"] = r.rawPathStates;
            j["approach_verified"] = r.approachVerified;
            Json lift = Json::array();
            for (const ArmVector &q : r.lift)
                lift.push_back(arm(q));
            j["lift"] = lift;
            j["lift_ok"] = r.liftOk;
            Json retreat = Json::array(), raise = Json::array();
            for (const ArmVector &q : r.retreat)
                retreat.push_back(arm(q));
            for (const ArmVector &q : r.raise)
                raise.push_back(arm(q));
            j["retreat"] = retreat;
            j["raise"] = raise;
            j["certify_mode"] = r.certifyMode;
            j["transfer_timing"] = r.transferTiming;
            j["certified"] = r.certified;
            j["certify_time"] = r.certifyTime;
            j["certify_note"] = r.certifyNote;
            j["replanned_for_certification"] = r.replanned;
            j["lift_height"] = r.liftHeight;
            j["retreat_distance"] = r.retreatDistance;
            j["raise_height"] = r.raiseHeight;

            const bool haveTrajectory = !r.trajectory.points.empty();
            j["execution_duration"] = haveTrajectory ? Json(r.executionDuration) : Json();
            j["arm_motion_duration"] = haveTrajectory ? Json(r.armMotionDuration) : Json();
            j["execution_lower_bound"] = haveTrajectory ? Json(r.executionLowerBound) : Json();
            Json phases = Json::array();
            for (const TrajectoryPhase &p : r.trajectory.phases)
                phases.push_back(Json{{"name", p.name},
                                      {"start", p.start},
                                      {"end", p.end},
                                      {"arm_motion", p.armMotion},
                                      {"lower_bound", p.lowerBound},
                                      {"time_optimal", p.timeOptimal}});
            j["phases"] = phases;
            j["trajectory_dt"] = haveTrajectory ? Json(r.trajectory.dt) : Json();
            j["trajectory_samples"] = r.trajectory.points.size();
            j["post_time"] = r.postTime;
            j["total_time"] = haveTrajectory ? Json(r.planTime + r.postTime + r.executionDuration) : Json();
            j["execution_note"] = r.executionNote;
            j["tree_vertices"] = r.treePoints.size();
            // moving target (null for a static one)
            j["target_velocity"] = r.moving ? vec(r.targetVelocity) : Json();
            const bool intercepted = r.moving && r.success;
            j["interception_time"] = intercepted ? Json(r.interceptionTime) : Json();
            j["modelled_plan_time"] = r.moving && r.modelledPlanTime > 0.0 ? Json(r.modelledPlanTime) : Json();
            j["grasp_time"] = intercepted ? Json(r.graspTime) : Json();
            j["execution_start"] = intercepted ? Json(r.executionStart) : Json();
            j["transfer_duration"] = intercepted ? Json(r.transferDuration) : Json();
            j["tracking_speed_ratio"] = intercepted ? Json(r.trackingSpeedRatio) : Json();
            j["target_position_at_interception"] = intercepted ? vec(r.targetAtInterception) : Json();
            if (r.moving)
            {
                j["breakdown"]["interception"] = r.timeInterception;
                j["total_time"] = intercepted ? Json(r.executionStart + r.executionDuration) : Json();
                Json attempts = Json::array();
                for (const InterceptionAttempt &a : r.interceptionAttempts)
                    attempts.push_back(Json{{"interception_time", a.interceptionTime},
                                            {"plan_time", a.planTime},
                                            {"transfer_duration", a.transferDuration},
                                            {"accepted", a.accepted},
                                            {"outcome", a.outcome}});
                j["interception_attempts"] = attempts;
            }
            else
                j["interception_attempts"] = Json();
            if (r.physicsRan)
                j["physics"] = Json{{"pass", r.physicsPass},
                                    {"lifted", r.physicsLifted},
                                    {"drift_m", r.physicsDrift},
                                    {"reason", r.physicsReason}};
            return j.dump(indent, ' ', false, Json::error_handler_t::replace);
        }

        void writeTextFile(const std::string &path, const std::string &text)
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            if (!out)
                throwError(path, ": cannot open for writing: ", std::strerror(errno));
            out << text;
            out.close();
            if (!out)
                throwError(path, ": write failed");
        }

        void writeJsonFile(const PlanRecord &record, const std::string &path)
        {
            writeTextFile(path, planRecordToJson(record) + "\n");
        }
    }  // namespace tools
}  // namespace ompl_grasp
