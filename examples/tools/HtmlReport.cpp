/* ompl_grasp tools: a self-contained HTML page showing one planning run in 3D (three.js). */
#include "HtmlReport.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <locale>
#include <sstream>

#include <ompl_grasp/Error.h>
#include <ompl_grasp/validity/Mesh.h>

namespace ompl_grasp
{
    namespace tools
    {
        namespace
        {
            /** Default location of Debian's libjs-three. */
            const char *const kDefaultThreeDir = "/usr/share/javascript/three";
            /** Largest trajectory frame rate embedded in the page (frames per second of trajectory time). */
            constexpr double kMaxFps = 30.0;
            /** More tree points than this are thinned with a fixed stride. */
            constexpr std::size_t kMaxTreePoints = 20000;
            /** Poses and tree points are stored as integers in units of 1e-4 (m, or quaternion components). */
            constexpr double kFixedScale = 1e4;

            bool readWholeFile(const std::string &path, std::string &out)
            {
                std::ifstream in(path, std::ios::binary);
                if (!in)
                    return false;
                std::ostringstream ss;
                ss << in.rdbuf();
                if (in.bad())
                    return false;
                out = ss.str();
                return !out.empty();
            }

            /** A locale-independent stream for numbers. */
            std::ostringstream numberStream()
            {
                std::ostringstream os;
                os.imbue(std::locale::classic());
                return os;
            }

            /** "%.4g" for the panel, "n/a" for a non-finite value. */
            std::string fmt4(double v)
            {
                if (!std::isfinite(v))
                    return "n/a";
                std::ostringstream os = numberStream();
                os.precision(4);
                os << v;
                return os.str();
            }

            /** A JSON number with 9 significant digits (the caller has checked it is finite). */
            std::string jsonNumber(double v)
            {
                std::ostringstream os = numberStream();
                os.precision(9);
                os << v;
                return os.str();
            }

            /** Append v rounded to 1e-4 as an integer number of 1e-4 units. */
            void appendFixed(std::string &out, double v)
            {
                char buf[32];
                const long long i = std::llround(v * kFixedScale);
                std::snprintf(buf, sizeof buf, "%lld", i == 0 ? 0LL : i);
                out += buf;
            }

            std::string htmlEscape(const std::string &s)
            {
                std::string out;
                out.reserve(s.size());
                for (char c : s)
                {
                    switch (c)
                    {
                        case '&':
                            out += "&amp;";
                            break;
                        case '<':
                            out += "&lt;";
                            break;
                        case '>':
                            out += "&gt;";
                            break;
                        case '"':
                            out += "&quot;";
                            break;
                        case '\'':
                            out += "&#39;";
                            break;
                        default:
                            out += c;
                    }
                }
                return out;
            }

            /** A JSON string literal that is also safe inside a <script> element (no "<", ">" or "&"). */
            std::string jsonString(const std::string &s)
            {
                std::string out = "\"";
                for (unsigned char c : s)
                {
                    if (c == '"' || c == '\\')
                    {
                        out += '\\';
                        out += static_cast<char>(c);
                    }
                    else if (c < 0x20 || c == '<' || c == '>' || c == '&' || c == 0x7f)
                    {
                        char buf[8];
                        std::snprintf(buf, sizeof buf, "\\u%04x", c);
                        out += buf;
                    }
                    else
                        out += static_cast<char>(c);
                }
                out += '"';
                return out;
            }

            bool finite3(const Eigen::Vector3d &v)
            {
                return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
            }

            bool finitePose(const Eigen::Isometry3d &X)
            {
                return X.matrix().allFinite();
            }

            /** Unit quaternion of the rotation part of X (orthonormalised if slightly off). */
            Eigen::Quaterniond rotationOf(const Eigen::Isometry3d &X)
            {
                Eigen::Quaterniond q(X.linear());
                q.normalize();
                if (q.w() < 0.0)
                    q.coeffs() = -q.coeffs();
                return q;
            }

            /** {"p":[x,y,z],"q":[x,y,z,w]} with 9 significant digits. */
            std::string jsonPose(const Eigen::Isometry3d &X)
            {
                const Eigen::Vector3d p = X.translation();
                const Eigen::Quaterniond q = rotationOf(X);
                return "{\"p\":[" + jsonNumber(p.x()) + "," + jsonNumber(p.y()) + "," + jsonNumber(p.z()) +
                       "],\"q\":[" + jsonNumber(q.x()) + "," + jsonNumber(q.y()) + "," + jsonNumber(q.z()) + "," +
                       jsonNumber(q.w()) + "]}";
            }

            std::string jsonVector(const Eigen::Vector3d &v)
            {
                return "[" + jsonNumber(v.x()) + "," + jsonNumber(v.y()) + "," + jsonNumber(v.z()) + "]";
            }

            std::string jsonShape(const ShapeSpec &shape)
            {
                if (shape.type == ShapeType::ConvexPolyhedron)
                {
                    // drawn as the triangles of its hull
                    const TriangleMesh hull = convexHullMesh(shape.vertices, "writeHtmlReport");
                    std::string out = "\"t\":\"mesh\",\"v\":[";
                    for (std::size_t i = 0; i < hull.vertices.size(); ++i)
                        for (int k = 0; k < 3; ++k)
                            out += (i || k ? "," : "") + jsonNumber(hull.vertices[i][k]);
                    out += "],\"f\":[";
                    for (std::size_t i = 0; i < hull.triangles.size(); ++i)
                        for (int k = 0; k < 3; ++k)
                            out += (i || k ? "," : "") + std::to_string(hull.triangles[i][k]);
                    return out + "]";
                }
                std::string out = "\"t\":";
                out += jsonString(shapeTypeName(shape.type));
                out += ",\"d\":[";
                for (std::size_t i = 0; i < shape.dimensions.size(); ++i)
                {
                    if (i)
                        out += ',';
                    out += jsonNumber(shape.dimensions[i]);
                }
                out += ']';
                return out;
            }

            /** JSON number or null (non-finite). */
            std::string jsonNumberOrNull(double v)
            {
                return std::isfinite(v) ? jsonNumber(v) : std::string("null");
            }

            /** Throws unless the record can be drawn (see writeHtmlReport()). */
            void validateRecord(const PlanRecord &record)
            {
                const std::string pre = "writeHtmlReport: PlanRecord.";
                for (std::size_t o = 0; o < record.objects.size(); ++o)
                {
                    const SceneObject &object = record.objects[o];
                    for (std::size_t p = 0; p < object.primitives.size(); ++p)
                    {
                        std::ostringstream field;
                        field << pre << "objects[" << o << "] ('" << object.id << "').primitives[" << p << "]";
                        object.primitives[p].shape.validate(field.str() + ".shape");
                        if (!finitePose(object.primitives[p].X_WS))
                            throwError(field.str(), ".X_WS: pose must be finite");
                    }
                    for (std::size_t m = 0; m < object.meshes.size(); ++m)
                    {
                        std::ostringstream field;
                        field << pre << "objects[" << o << "] ('" << object.id << "').meshes[" << m << "]";
                        if (!object.meshes[m].mesh || object.meshes[m].mesh->triangles.empty())
                            throwError(field.str(), ".mesh: no triangles");
                        if (!finitePose(object.meshes[m].X_WM))
                            throwError(field.str(), ".X_WM: pose must be finite");
                    }
                    for (std::size_t m = 0; m < object.planes.size(); ++m)
                        if (!finitePose(object.planes[m].X_WP) || !object.planes[m].coef.allFinite() ||
                            !(object.planes[m].coef.head<3>().norm() > 0.0))
                            throwError(pre, "objects[", o, "] ('", object.id, "').planes[", m,
                                       "]: pose and coefficients must be finite, the normal non-zero");
                }
                const std::vector<TrajectoryPoint> &points = record.trajectory.points;
                for (std::size_t k = 0; k < points.size(); ++k)
                {
                    if (!std::isfinite(points[k].t))
                        throwError(pre, "trajectory.points[", k, "].t: time must be finite, got ", points[k].t);
                    if (k > 0 && points[k].t < points[k - 1].t)
                        throwError(pre, "trajectory.points[", k, "].t: times must not decrease, got ", points[k].t,
                                   " after ", points[k - 1].t);
                }
                for (std::size_t i = 0; i < record.links.size(); ++i)
                {
                    const LinkTrack &link = record.links[i];
                    std::ostringstream field;
                    field << pre << "links[" << i << "] ('" << link.link << "')";
                    link.shape.validate(field.str() + ".shape");
                    const std::size_t n = link.X_WS.size();
                    if (!points.empty() && n != points.size())
                        throwError(field.str(), ".X_WS: expected ", points.size(),
                                   " poses (one per trajectory sample), got ", n);
                    if (points.empty() && n > 1)
                        throwError(field.str(), ".X_WS: expected 0 or 1 poses without a trajectory, got ", n);
                    for (std::size_t k = 0; k < n; ++k)
                        if (!finitePose(link.X_WS[k]))
                            throwError(field.str(), ".X_WS[", k, "]: pose must be finite");
                }
                const std::vector<Contact> &contacts = record.grasp.contacts;
                for (std::size_t c = 0; c < contacts.size(); ++c)
                {
                    if (!finite3(contacts[c].position))
                        throwError(pre, "grasp.contacts[", c, "].position: must be finite");
                    if (!finite3(contacts[c].normal))
                        throwError(pre, "grasp.contacts[", c, "].normal: must be finite");
                }
                if (!finitePose(record.grasp.X_WG))
                    throwError(pre, "grasp.X_WG: pose must be finite");
                for (std::size_t k = 0; k < record.treePoints.size(); ++k)
                    if (!finite3(record.treePoints[k]))
                        throwError(pre, "treePoints[", k, "]: must be finite");
                for (std::size_t k = 0; k < record.foundGrasps.size(); ++k)
                {
                    const FoundGrasp &f = record.foundGrasps[k];
                    if (!finitePose(f.X_WG))
                        throwError(pre, "foundGrasps[", k, "].X_WG: pose must be finite");
                    for (std::size_t h = 0; h < f.hand.size(); ++h)
                    {
                        if (f.hand[h].first >= record.links.size())
                            throwError(pre, "foundGrasps[", k, "].hand[", h, "]: link index ", f.hand[h].first,
                                       " not below links.size() ", record.links.size());
                        if (!finitePose(f.hand[h].second))
                            throwError(pre, "foundGrasps[", k, "].hand[", h, "]: pose must be finite");
                    }
                }
            }

            /** Indices of the trajectory samples embedded in the page: the first, then each sample at least
                1/kMaxFps s after the previously kept one, and the last. */
            std::vector<std::size_t> keptSamples(const std::vector<TrajectoryPoint> &points)
            {
                std::vector<std::size_t> kept;
                if (points.empty())
                    return kept;
                kept.push_back(0);
                const double minStep = 1.0 / kMaxFps - 1e-9;
                for (std::size_t k = 1; k + 1 < points.size(); ++k)
                    if (points[k].t - points[kept.back()].t >= minStep)
                        kept.push_back(k);
                if (points.size() > 1)
                    kept.push_back(points.size() - 1);
                return kept;
            }

            /** The embedded data: one JavaScript object literal (valid JSON). */
            std::string buildData(const PlanRecord &record, std::size_t &treeShown)
            {
                std::string out;
                out.reserve(1 << 16);
                out += "{\"target\":" + jsonString(record.target);
                out += std::string(",\"success\":") + (record.success ? "true" : "false");

                // scene objects
                out += ",\"objects\":[";
                for (std::size_t o = 0; o < record.objects.size(); ++o)
                {
                    const SceneObject &object = record.objects[o];
                    if (o)
                        out += ',';
                    out += "{\"id\":" + jsonString(object.id) + ",\"prims\":[";
                    for (std::size_t p = 0; p < object.primitives.size(); ++p)
                    {
                        if (p)
                            out += ',';
                        const ScenePrimitive &prim = object.primitives[p];
                        out += "{" + jsonShape(prim.shape) + ",\"X\":" + jsonPose(prim.X_WS) + "}";
                    }
                    bool first = object.primitives.empty();
                    // meshes: their triangles (vertices in the mesh frame, 9 significant digits)
                    for (const SceneMesh &m : object.meshes)
                    {
                        out += first ? "" : ",";
                        first = false;
                        out += "{\"t\":\"mesh\",\"v\":[";
                        for (std::size_t i = 0; i < m.mesh->vertices.size(); ++i)
                        {
                            const Eigen::Vector3d &v = m.mesh->vertices[i];
                            out += (i ? "," : "") + jsonNumber(v.x()) + "," + jsonNumber(v.y()) + "," + jsonNumber(v.z());
                        }
                        out += "],\"f\":[";
                        for (std::size_t i = 0; i < m.mesh->triangles.size(); ++i)
                        {
                            const Eigen::Vector3i &t = m.mesh->triangles[i];
                            out += (i ? "," : "") + std::to_string(t[0]) + "," + std::to_string(t[1]) + "," +
                                   std::to_string(t[2]);
                        }
                        out += "],\"X\":" + jsonPose(m.X_WM) + "}";
                    }
                    // planes: drawn as a 3 m square, 2 mm thin box whose top face is the plane, centred at the plane's
                    // point nearest the world origin
                    for (const ScenePlane &pl : object.planes)
                    {
                        out += first ? "" : ",";
                        first = false;
                        const double len = pl.coef.head<3>().norm();
                        const Eigen::Vector3d n = pl.X_WP.linear() * (pl.coef.head<3>() / len);
                        const Eigen::Vector3d p0 = pl.X_WP * (-pl.coef[3] / len * (pl.coef.head<3>() / len));
                        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                        X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
                        X.translation() = n * n.dot(p0) - 0.001 * n;
                        out += "{\"t\":\"box\",\"d\":[3,3,0.002],\"X\":" + jsonPose(X) + "}";
                    }
                    out += "]}";
                }
                out += ']';
                // a mesh target's abstraction (its approach parts)
                out += ",\"abstraction\":[";
                for (std::size_t p = 0; p < record.targetParts.size(); ++p)
                    out += (p ? "," : "") + std::string("{") + jsonShape(record.targetParts[p].shape) +
                           ",\"X\":" + jsonPose(record.targetParts[p].X_WS) + "}";
                out += ']';

                // robot primitives
                out += ",\"links\":[";
                bool anyPose = false;
                for (std::size_t i = 0; i < record.links.size(); ++i)
                {
                    if (i)
                        out += ',';
                    out += "{\"name\":" + jsonString(record.links[i].link) + "," + jsonShape(record.links[i].shape) +
                           "}";
                    anyPose = anyPose || !record.links[i].X_WS.empty();
                }
                out += ']';

                // frames: times (s) and, per frame and link, px py pz qx qy qz qw in 1e-4 units; links with no
                // pose (only possible without a trajectory) are not drawn
                const std::vector<TrajectoryPoint> &points = record.trajectory.points;
                std::vector<std::size_t> kept = keptSamples(points);
                const bool staticRobot = points.empty() && anyPose;
                out += ",\"frames\":{\"t\":[";
                if (staticRobot)
                    out += "0";
                for (std::size_t j = 0; j < kept.size(); ++j)
                {
                    if (j)
                        out += ',';
                    out += jsonNumber(points[kept[j]].t);
                }
                out += "],\"drawn\":[";
                for (std::size_t i = 0; i < record.links.size(); ++i)
                {
                    if (i)
                        out += ',';
                    out += record.links[i].X_WS.empty() ? "0" : "1";
                }
                out += "],\"pose\":[";
                bool first = true;
                const std::size_t frameCount = staticRobot ? 1 : kept.size();
                for (std::size_t j = 0; j < frameCount; ++j)
                {
                    for (const LinkTrack &link : record.links)
                    {
                        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                        if (!link.X_WS.empty())
                            X = link.X_WS[staticRobot ? 0 : kept[j]];
                        const Eigen::Vector3d p = X.translation();
                        const Eigen::Quaterniond q = rotationOf(X);
                        const double values[7] = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()};
                        for (double v : values)
                        {
                            if (!first)
                                out += ',';
                            first = false;
                            appendFixed(out, v);
                        }
                    }
                }
                out += "]}";

                // phases of the trajectory (labels)
                out += ",\"phases\":[";
                for (std::size_t i = 0; i < record.trajectory.phases.size(); ++i)
                {
                    const TrajectoryPhase &phase = record.trajectory.phases[i];
                    if (i)
                        out += ',';
                    out += "{\"name\":" + jsonString(phase.name) + ",\"start\":" + jsonNumberOrNull(phase.start) +
                           ",\"end\":" + jsonNumberOrNull(phase.end) + "}";
                }
                out += ']';

                // grasp
                out += ",\"grasp\":{\"valid\":";
                out += record.grasp.valid ? "true" : "false";
                out += ",\"X\":" + jsonPose(record.grasp.X_WG) + ",\"contacts\":[";
                for (std::size_t c = 0; c < record.grasp.contacts.size(); ++c)
                {
                    const Contact &contact = record.grasp.contacts[c];
                    if (c)
                        out += ',';
                    out += "{\"p\":" + jsonVector(contact.position) + ",\"n\":" + jsonVector(contact.normal) +
                           ",\"link\":" + std::to_string(contact.link) + "}";
                }
                out += "]}";

                // grasps a failed run found: grasp frame and the closed hand's primitives (by link index)
                out += ",\"found\":[";
                for (std::size_t k = 0; k < record.foundGrasps.size(); ++k)
                {
                    const FoundGrasp &f = record.foundGrasps[k];
                    if (k)
                        out += ',';
                    out += "{\"X\":" + jsonPose(f.X_WG) + ",\"quality\":" + jsonNumberOrNull(f.quality) + ",\"hand\":[";
                    for (std::size_t h = 0; h < f.hand.size(); ++h)
                    {
                        if (h)
                            out += ',';
                        out += "{\"i\":" + std::to_string(f.hand[h].first) + ",\"X\":" + jsonPose(f.hand[h].second) + "}";
                    }
                    out += "]}";
                }
                out += ']';

                // tree points (1e-4 m units), thinned with a fixed stride above kMaxTreePoints
                const std::size_t n = record.treePoints.size();
                const std::size_t stride = n > kMaxTreePoints ? (n + kMaxTreePoints - 1) / kMaxTreePoints : 1;
                out += ",\"tree\":[";
                treeShown = 0;
                for (std::size_t k = 0; k < n; k += stride)
                {
                    const Eigen::Vector3d &p = record.treePoints[k];
                    if (treeShown++)
                        out += ',';
                    appendFixed(out, p.x());
                    out += ',';
                    appendFixed(out, p.y());
                    out += ',';
                    appendFixed(out, p.z());
                }
                out += "]}";
                return out;
            }

            std::string row(const std::string &name, const std::string &valueHtml)
            {
                return "<tr><th>" + htmlEscape(name) + "</th><td>" + valueHtml + "</td></tr>\n";
            }

            std::string seconds(double v)
            {
                return fmt4(v) + " s";
            }

            std::string percent(double fraction)
            {
                std::ostringstream os = numberStream();
                os.setf(std::ios::fixed);
                os.precision(2);
                os << 100.0 * fraction << "%";
                return os.str();
            }

            /** The side panel (static HTML). */
            std::string buildPanel(const PlanRecord &record, std::size_t treeShown)
            {
                std::string out;
                if (!record.panelRows.empty())
                {
                    // a run that is not one plan (a conveyor sequence): its own title and rows
                    out += "<h1>" + htmlEscape(record.panelTitle) + "</h1>\n";
                    out += "<div id=\"result\" class=\"result " + std::string(record.success ? "ok" : "fail") +
                           "\">" + htmlEscape(record.reason.empty() ? "DONE" : record.reason) + "</div>\n<table>\n";
                    for (const auto &r : record.panelRows)
                        out += row(r.first, htmlEscape(r.second));
                    return out + "</table>\n";
                }
                out += "<h1>ompl_grasp plan</h1>\n";
                if (record.success)
                    out += "<div id=\"result\" class=\"result ok\">SUCCESS</div>\n";
                else
                    out += "<div id=\"result\" class=\"result fail\">FAILED" +
                           (record.reason.empty() ? std::string() : ": " + htmlEscape(record.reason)) + "</div>\n";

                out += "<table>\n";
                out += row("robot", htmlEscape(record.robot));
                out += row("scene", htmlEscape(record.scene));
                out += row("target", htmlEscape(record.target));
                if (!record.success)
                    out += row("grasps found", std::to_string(record.foundGrasps.size()) +
                                                   (record.foundGrasps.empty() ? "" : " (drawn as blue hands)"));
                out += row("planner", htmlEscape(record.planner));
                out += row("seed", std::to_string(record.seed));
                out += row("time limit", seconds(record.timeLimit));
                out += "</table>\n";

                // planning time and its breakdown
                out += "<h2>Planning time</h2>\n<div class=\"big\">plan time <b id=\"plan-time\">" +
                       seconds(record.planTime) + "</b></div>\n";
                struct Part
                {
                    const char *name;
                    const char *color;
                    double value;
                };
                const double rrt = std::isfinite(record.timeRrt) ? std::max(0.0, record.timeRrt) : 0.0;
                const double approach = std::isfinite(record.timeApproach) ? std::max(0.0, record.timeApproach) : 0.0;
                const double scoring = std::isfinite(record.timeScoring) ? std::max(0.0, record.timeScoring) : 0.0;
                const double ik = std::isfinite(record.timeIk) ? std::max(0.0, record.timeIk) : 0.0;
                const double sum = rrt + approach + scoring + ik;
                const double plan = std::isfinite(record.planTime) ? std::max(0.0, record.planTime) : 0.0;
                const double other = plan > sum ? plan - sum : 0.0;
                const Part parts[5] = {{"RRT", "#4c78a8", rrt},
                                       {"approach", "#f58518", approach},
                                       {"scoring", "#54a24b", scoring},
                                       {"IK", "#b279a2", ik},
                                       {"other", "#bab0ac", other}};
                const double total = std::max(plan, sum);
                out += "<div class=\"bar\" id=\"time-bar\">";
                if (total > 0.0)
                    for (const Part &part : parts)
                        if (part.value > 0.0)
                            out += std::string("<span style=\"width:") + percent(part.value / total) +
                                   ";background:" + part.color + "\" title=\"" + part.name + " " +
                                   seconds(part.value) + "\"></span>";
                out += "</div>\n<table class=\"legend\">\n";
                const double rawParts[5] = {record.timeRrt, record.timeApproach, record.timeScoring, record.timeIk,
                                            other};
                for (int i = 0; i < 5; ++i)
                {
                    const std::string share = total > 0.0 ? " (" + percent(parts[i].value / total) + ")" : "";
                    out += std::string("<tr><th><i style=\"background:") + parts[i].color + "\"></i>" +
                           parts[i].name + "</th><td>" + seconds(rawParts[i]) + share + "</td></tr>\n";
                }
                out += "</table>\n<table>\n";
                out += row("grasp attempts", std::to_string(record.graspAttempts));
                out += "</table>\n";

                // grasp
                out += "<h2>Grasp</h2>\n<table>\n";
                out += row("quality", fmt4(record.grasp.quality) +
                                          (record.grasp.scorer.empty() ? "" : " (" + htmlEscape(record.grasp.scorer) +
                                                                                  ")"));
                out += row("contacts", std::to_string(record.grasp.contacts.size()));
                out += row("force closure", record.grasp.forceClosure ? "yes" : "no");
                out += row("path length", fmt4(record.pathLength) + " rad");
                out += row("path waypoints", std::to_string(record.path.size()));
                out += "</table>\n";

                // execution
                out += "<h2>Execution</h2>\n<table>\n";
                out += row("duration", seconds(record.executionDuration));
                out += row("arm motion", seconds(record.armMotionDuration));
                out += row("lower bound", seconds(record.executionLowerBound));
                if (record.executionLowerBound > 0.0 && std::isfinite(record.armMotionDuration))
                    out += row("arm motion / bound", fmt4(record.armMotionDuration / record.executionLowerBound));
                out += "</table>\n";
                const double execMax = std::max({std::isfinite(record.executionDuration) ? record.executionDuration : 0.0,
                                                 std::isfinite(record.executionLowerBound) ? record.executionLowerBound
                                                                                            : 0.0});
                if (execMax > 0.0)
                {
                    auto bar = [&](const char *label, const char *color, double v) {
                        const double w = std::isfinite(v) ? std::max(0.0, v) / execMax : 0.0;
                        return std::string("<div class=\"cmp\"><em>") + label +
                               "</em><div class=\"bar\"><span style=\"width:" + percent(w) + ";background:" + color +
                               "\"></span></div></div>\n";
                    };
                    out += bar("duration", "#4c78a8", record.executionDuration);
                    out += bar("lower bound", "#bab0ac", record.executionLowerBound);
                }

                // tree
                out += "<h2>Planner tree</h2>\n<table>\n";
                std::string tree = std::to_string(record.treePoints.size()) + " vertices";
                if (treeShown != record.treePoints.size())
                    tree += " (showing " + std::to_string(treeShown) + ")";
                out += row("grasp-frame points", tree);
                out += "</table>\n";

                if (record.physicsRan)
                {
                    out += "<h2>Physics</h2>\n<table>\n";
                    out += row("result", record.physicsPass ? "pass" : "fail");
                    out += row("lifted", record.physicsLifted ? "yes" : "no");
                    out += row("drift", fmt4(record.physicsDrift) + " m");
                    if (!record.physicsReason.empty())
                        out += row("reason", htmlEscape(record.physicsReason));
                    out += "</table>\n";
                }

                if (!record.params.empty())
                {
                    out += "<h2>Parameters</h2>\n<table>\n";
                    for (const auto &param : record.params)
                        out += row(param.first, htmlEscape(param.second));
                    out += "</table>\n";
                }
                return out;
            }

            const char *const kStyle = R"CSS(
html, body { margin: 0; height: 100%; overflow: hidden; font: 13px/1.35 sans-serif; color: #222; }
#view { position: absolute; left: 0; top: 0; right: 340px; bottom: 44px; background: #eef1f5; }
#view canvas { display: block; }
#controls { position: absolute; left: 0; right: 340px; bottom: 0; height: 44px; display: flex; align-items: center;
            gap: 10px; padding: 0 10px; box-sizing: border-box; background: #fafbfc; border-top: 1px solid #ccd; }
#controls input[type=range] { flex: 1; }
#time { font-variant-numeric: tabular-nums; min-width: 150px; }
#phase { min-width: 70px; color: #555; }
#panel { position: absolute; right: 0; top: 0; bottom: 0; width: 340px; overflow-y: auto; box-sizing: border-box;
         padding: 8px 12px; background: #fff; border-left: 1px solid #ccd; }
h1 { font-size: 17px; margin: 2px 0 8px; }
h2 { font-size: 14px; margin: 14px 0 4px; border-bottom: 1px solid #dde; }
table { border-collapse: collapse; width: 100%; }
th { width: 45%; text-align: left; font-weight: normal; color: #555; padding: 1px 6px 1px 0; white-space: nowrap; vertical-align: top; }
td { padding: 1px 0; word-break: break-all; }
.result { font-weight: bold; padding: 4px 8px; border-radius: 4px; }
.result.ok { background: #d8f0d8; color: #1d6b1d; }
.result.fail { background: #f6d6d6; color: #8b1a1a; }
.big { margin: 4px 0; }
.bar { display: flex; height: 14px; background: #eee; border-radius: 3px; overflow: hidden; margin: 4px 0; }
.bar span { display: block; height: 100%; }
.legend i { display: inline-block; width: 10px; height: 10px; margin-right: 5px; vertical-align: -1px; }
.cmp { display: flex; align-items: center; gap: 6px; }
.cmp em { font-style: normal; width: 80px; color: #555; }
.cmp .bar { flex: 1; }
#nogl { position: absolute; left: 20px; top: 20px; color: #8b1a1a; }
)CSS";

            /** Installed first: any error (including a failure to create the WebGL context) is recorded. */
            const char *const kErrorHook = R"JS(
window.onerror = function (message) {
    document.body.setAttribute('data-status', 'error: ' + message);
    var el = document.getElementById('nogl');
    if (el) el.textContent = 'Error: ' + message;
};
)JS";

            const char *const kMain = R"JS(
(function () {
    'use strict';
    var D = OMPL_GRASP_DATA;
    var S = 1e-4;  // fixed-point unit of poses and tree points
    var view = document.getElementById('view');
    var renderer = new THREE.WebGLRenderer({ antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0xeef1f5);
    view.appendChild(renderer.domElement);

    var scene = new THREE.Scene();
    var camera = new THREE.PerspectiveCamera(45, 1, 0.005, 200);
    camera.up.set(0, 0, 1);  // world z is up
    var hemi = new THREE.HemisphereLight(0xffffff, 0x8090a0, 0.75);
    hemi.position.set(0, 0, 1);
    scene.add(hemi);
    var sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(2, -1.5, 4);
    scene.add(sun);

    // A mesh geometry in the shape frame S of ompl_grasp (cylinder-like axes along +z).
    function geometryFor(t, d) {
        var g;
        switch (t) {
        case 'box': g = new THREE.BoxBufferGeometry(d[0], d[1], d[2]); break;
        case 'sphere': g = new THREE.SphereBufferGeometry(d[0], 24, 16); break;
        case 'cylinder': g = new THREE.CylinderBufferGeometry(d[1], d[1], d[0], 32); g.rotateX(Math.PI / 2); break;
        case 'cone': g = new THREE.ConeBufferGeometry(d[1], d[0], 32); g.rotateX(Math.PI / 2); break;
        case 'truncated_cone':
            g = new THREE.CylinderBufferGeometry(d[2], d[1], d[0], 32); g.rotateX(Math.PI / 2); break;
        case 'ellipsoid': g = new THREE.SphereBufferGeometry(1, 32, 16); g.scale(d[0], d[1], d[2]); break;
        case 'capsule': {
            var L = d[0], r = d[1], pts = [], n = 8, i, a;
            for (i = 0; i <= n; ++i) {
                a = -Math.PI / 2 + (Math.PI / 2) * i / n;
                pts.push(new THREE.Vector2(r * Math.cos(a), -L / 2 + r * Math.sin(a)));
            }
            for (i = 0; i <= n; ++i) {
                a = (Math.PI / 2) * i / n;
                pts.push(new THREE.Vector2(r * Math.cos(a), L / 2 + r * Math.sin(a)));
            }
            g = new THREE.LatheBufferGeometry(pts, 32); g.rotateX(Math.PI / 2); break;
        }
        default: throw new Error('unknown shape type ' + t);
        }
        return g;
    }
    // A triangle mesh from flat vertex (x y z ...) and index (i j k ...) arrays; normals per vertex (winding of real
    // files may be inconsistent: the material is double-sided).
    function triangleGeometry(v, f) {
        var g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
        g.setIndex(f);
        g.computeVertexNormals();
        return g;
    }
    function material(color, opacity) {
        var m = new THREE.MeshPhongMaterial({ color: color, side: THREE.DoubleSide, shininess: 30 });
        if (opacity < 1) { m.transparent = true; m.opacity = opacity; m.depthWrite = false; }
        return m;
    }

    var box = new THREE.Box3();
    var tmpBox = new THREE.Box3();

    // scene objects (static)
    var objectGroup = new THREE.Group();
    scene.add(objectGroup);
    D.objects.forEach(function (o) {
        var isTarget = o.id === D.target;
        o.prims.forEach(function (p) {
            // a failed plan shows the obstacles translucent, so that a target inside a cage or a shelf is seen
            var mesh = new THREE.Mesh(p.t === 'mesh' ? triangleGeometry(p.v, p.f) : geometryFor(p.t, p.d),
                                      material(isTarget ? 0xe8833a : 0xa7b1bd, isTarget || D.success ? 1 : 0.35));
            mesh.position.fromArray(p.X.p);
            mesh.quaternion.fromArray(p.X.q);
            mesh.name = o.id;
            objectGroup.add(mesh);
            mesh.updateMatrixWorld(true);
            box.union(tmpBox.setFromObject(mesh));
        });
    });

    // a mesh target's abstraction: the primitives its approach rules come from, translucent over the mesh
    D.abstraction.forEach(function (p) {
        var mesh = new THREE.Mesh(p.t === 'mesh' ? triangleGeometry(p.v, p.f) : geometryFor(p.t, p.d),
                                  material(0x3aa7e8, 0.3));
        mesh.position.fromArray(p.X.p);
        mesh.quaternion.fromArray(p.X.q);
        mesh.name = D.target + ' (abstraction)';
        objectGroup.add(mesh);
    });

    // robot primitives, posed per frame
    var T = D.frames.t, P = D.frames.pose, nl = D.links.length, nf = T.length;
    // parts named "object:..." are moving objects (a conveyor run): orange, hidden while far below the scene
    var movingObject = D.links.map(function (l) { return /^object:/.test(l.name); });
    var drawn = D.links.map(function (l, i) { return nf > 0 && D.frames.drawn[i] === 1; });
    var links = D.links.map(function (l, i) {
        var hand = /bh|finger|palm|hand/i.test(l.name);
        var geometry = l.t === 'mesh' ? triangleGeometry(l.v, l.f) : geometryFor(l.t, l.d);
        var mesh = new THREE.Mesh(geometry, material(movingObject[i] ? 0xe8833a : (hand ? 0x506f9e : 0xd5d9e0), 1));
        mesh.name = l.name;
        mesh.visible = drawn[i];
        scene.add(mesh);
        return mesh;
    });
    var qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
    function poseAt(frame, i, alpha, mesh) {
        var a = (frame * nl + i) * 7, b = a + (alpha > 0 ? nl * 7 : 0);
        mesh.position.set(P[a] * S + (P[b] - P[a]) * S * alpha, P[a + 1] * S + (P[b + 1] - P[a + 1]) * S * alpha,
                          P[a + 2] * S + (P[b + 2] - P[a + 2]) * S * alpha);
        qa.set(P[a + 3], P[a + 4], P[a + 5], P[a + 6]).normalize();
        if (alpha > 0) {
            qb.set(P[b + 3], P[b + 4], P[b + 5], P[b + 6]).normalize();
            qa.slerp(qb, alpha);
        }
        mesh.quaternion.copy(qa);
    }
    var duration = nf > 0 ? T[nf - 1] - T[0] : 0;
    function phaseAt(t) {
        for (var i = D.phases.length - 1; i >= 0; --i)
            if (D.phases[i].start !== null && t >= D.phases[i].start) return D.phases[i].name;
        return '';
    }
    var timeLabel = document.getElementById('time'), phaseLabel = document.getElementById('phase');
    var slider = document.getElementById('slider');
    slider.max = duration > 0 ? duration : 0;
    function setTime(t) {
        if (nf === 0) return;
        var abs = T[0] + t, lo = 0, hi = nf - 1;
        while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (T[mid] <= abs) lo = mid; else hi = mid; }
        var frame = lo, alpha = 0;
        if (nf > 1 && abs >= T[hi]) { frame = hi; }
        else if (nf > 1 && T[hi] > T[lo]) { alpha = Math.min(1, Math.max(0, (abs - T[lo]) / (T[hi] - T[lo]))); }
        for (var i = 0; i < nl; ++i) {
            if (!drawn[i]) continue;
            poseAt(frame, i, frame === nf - 1 ? 0 : alpha, links[i]);
            if (movingObject[i]) links[i].visible = links[i].position.z > -50;
        }
        timeLabel.textContent = 't = ' + abs.toFixed(2) + ' / ' + (nf ? T[nf - 1] : 0).toFixed(2) + ' s';
        phaseLabel.textContent = phaseAt(abs);
    }
    setTime(0);
    links.forEach(function (m, i) {
        if (m.visible && !movingObject[i]) { m.updateMatrixWorld(true); box.union(tmpBox.setFromObject(m)); }
    });

    // grasp: contacts (sphere at the contact, arrow along the normal ending at it) and the grasp frame
    var graspGroup = new THREE.Group();
    scene.add(graspGroup);
    var contactMaterial = new THREE.MeshPhongMaterial({ color: 0xd62728 });
    D.grasp.contacts.forEach(function (c) {
        var s = new THREE.Mesh(new THREE.SphereBufferGeometry(0.006, 16, 12), contactMaterial);
        s.position.fromArray(c.p);
        graspGroup.add(s);
        var n = new THREE.Vector3().fromArray(c.n);
        if (n.lengthSq() > 0) {
            n.normalize();
            var len = 0.05, origin = new THREE.Vector3().fromArray(c.p).addScaledVector(n, -len);
            graspGroup.add(new THREE.ArrowHelper(n, origin, len, 0xd62728, 0.016, 0.009));
        }
    });
    if (D.grasp.valid) {
        var axes = new THREE.AxesHelper(0.06);
        axes.position.fromArray(D.grasp.X.p);
        axes.quaternion.fromArray(D.grasp.X.q);
        graspGroup.add(axes);
    }

    // failed plan: the target marked (a box around it and an arrow down onto it), the grasps found as ghost hands
    if (!D.success) {
        var targetBox = new THREE.Box3();
        objectGroup.children.forEach(function (m) { if (m.name === D.target) targetBox.union(tmpBox.setFromObject(m)); });
        if (!targetBox.isEmpty()) {
            var marker = new THREE.Box3Helper(targetBox.clone().expandByScalar(0.01), 0xd62728);
            marker.name = 'target-marker';
            scene.add(marker);
            var top = targetBox.getCenter(new THREE.Vector3());
            top.z = targetBox.max.z + 0.02;
            var arrowLen = Math.max(0.1, targetBox.getSize(new THREE.Vector3()).length());
            scene.add(new THREE.ArrowHelper(new THREE.Vector3(0, 0, -1), top.clone().add(new THREE.Vector3(0, 0, arrowLen)),
                                            arrowLen, 0xd62728, 0.04, 0.025));
        }
        var ghost = material(0x2a7fd4, 0.35);
        D.found.forEach(function (f) {
            f.hand.forEach(function (h) {
                var l = D.links[h.i];
                var m = new THREE.Mesh(geometryFor(l.t, l.d), ghost);
                m.position.fromArray(h.X.p);
                m.quaternion.fromArray(h.X.q);
                m.name = 'found-grasp';
                graspGroup.add(m);
            });
            var a = new THREE.AxesHelper(0.04);
            a.position.fromArray(f.X.p);
            a.quaternion.fromArray(f.X.q);
            graspGroup.add(a);
        });
    }

    // planner tree: grasp-frame positions
    var treeObject = null;
    if (D.tree.length) {
        var pos = new Float32Array(D.tree.length);
        for (var i = 0; i < D.tree.length; ++i) pos[i] = D.tree[i] * S;
        var tg = new THREE.BufferGeometry();
        tg.setAttribute('position', new THREE.BufferAttribute(pos, 3));
        treeObject = new THREE.Points(tg, new THREE.PointsMaterial({ color: 0x17a398, size: 3, sizeAttenuation: false }));
        scene.add(treeObject);
    }

    // frame the view: everything drawn, seen obliquely from the front right, z up
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, -0.5, 0), new THREE.Vector3(0.5, 0.5, 1));
    var center = box.getCenter(new THREE.Vector3());
    var radius = Math.max(0.2, box.getSize(new THREE.Vector3()).length() / 2);
    var grid = new THREE.GridHelper(Math.ceil(radius * 4), Math.ceil(radius * 4) * 5, 0x99a3ad, 0xcfd6dd);
    grid.rotateX(Math.PI / 2);  // into the world xy plane
    grid.position.set(Math.round(center.x), Math.round(center.y), 0);
    scene.add(grid);
    scene.add(new THREE.AxesHelper(0.2));
    // outside the bounding sphere of everything drawn (objects and robot), far enough for the 45 deg view to hold it
    camera.position.copy(center).add(new THREE.Vector3(1.1, -1.5, 0.9).normalize()
                                     .multiplyScalar(radius / Math.sin(Math.PI / 8) * 1.05));
    camera.near = radius / 200; camera.far = radius * 50; camera.updateProjectionMatrix();
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(center);
    controls.update();

    function resize() {
        var w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
        renderer.setSize(w, h);
        camera.aspect = w / h;
        camera.updateProjectionMatrix();
    }
    window.addEventListener('resize', resize);
    resize();

    // controls: play/pause, time slider, layer toggles
    var playing = duration > 0, t = 0, last = null;
    var playButton = document.getElementById('play');
    function showPlaying() { playButton.textContent = playing ? 'Pause' : 'Play'; }
    playButton.disabled = !(duration > 0);
    playButton.addEventListener('click', function () {
        playing = !playing;
        if (playing && t >= duration) t = 0;
        showPlaying();
    });
    slider.addEventListener('input', function () { t = parseFloat(slider.value) || 0; playing = false; showPlaying(); });
    window.addEventListener('keydown', function (e) { if (e.key === ' ' && duration > 0) { e.preventDefault(); playButton.click(); } });
    function toggle(id, obj) {
        var box = document.getElementById(id);
        if (!obj) { box.disabled = true; return; }
        box.addEventListener('change', function () { obj.visible = box.checked; });
    }
    toggle('show-tree', treeObject);
    toggle('show-grasp', graspGroup);
    toggle('show-objects', objectGroup);
    // "#t=1.5" in the address shows that time (s from the start), paused
    var hashTime = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
    if (hashTime && isFinite(parseFloat(hashTime[1]))) {
        t = Math.min(Math.max(0, parseFloat(hashTime[1])), duration);
        playing = false;
        slider.value = t;
    }
    showPlaying();

    // after the first frame: report for automatic checks (distinct colours of the canvas)
    function selfCheck() {
        var gl = renderer.getContext(), w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
        var px = new Uint8Array(w * h * 4), colours = {}, count = 0;
        gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
        for (var k = 0; k < px.length && count < 100000; k += 4 * 7) {
            var key = (px[k] << 16) | (px[k + 1] << 8) | px[k + 2];
            if (!colours[key]) { colours[key] = 1; ++count; }
        }
        document.body.setAttribute('data-render', String(count));
        if (document.body.getAttribute('data-status') === 'loading') document.body.setAttribute('data-status', 'ok');
    }
    var checked = false, holdAtEnd = 1.0;
    function frame(now) {
        if (last === null) last = now;
        var step = Math.min(0.1, Math.max(0, (now - last) / 1000));
        last = now;
        if (playing) {
            t += step;
            if (t > duration + holdAtEnd) t = 0;
            slider.value = Math.min(t, duration);
        }
        setTime(Math.min(t, duration));
        controls.update();
        renderer.render(scene, camera);
        if (!checked) { checked = true; selfCheck(); }
        requestAnimationFrame(frame);
    }
    requestAnimationFrame(frame);
})();
)JS";

            /** The three.js sources (three.min.js, OrbitControls.js) from OMPL_GRASP_THREEJS_DIR or the default. */
            void loadThreeJs(std::string &three, std::string &orbit)
            {
                const char *env = std::getenv("OMPL_GRASP_THREEJS_DIR");
                const bool fromEnv = env != nullptr && env[0] != '\0';
                const std::string dir = fromEnv ? std::string(env) : std::string(kDefaultThreeDir);
                const std::string origin = fromEnv ? " (from OMPL_GRASP_THREEJS_DIR)" :
                                                     " (default; set OMPL_GRASP_THREEJS_DIR or install libjs-three)";
                const std::string threePath = dir + "/three.min.js";
                if (!readWholeFile(threePath, three))
                    throwError("writeHtmlReport: three.js not found: cannot read '", threePath, "'", origin);
                const std::string orbitPaths[2] = {dir + "/examples/js/controls/OrbitControls.js",
                                                   dir + "/OrbitControls.js"};
                for (const std::string &p : orbitPaths)
                    if (readWholeFile(p, orbit))
                        break;
                if (orbit.empty())
                    throwError("writeHtmlReport: three.js OrbitControls not found: cannot read '", orbitPaths[0],
                               "' or '", orbitPaths[1], "'", origin);
                // inlined verbatim: a closing script tag inside would end the element early
                for (const std::string *src : {&three, &orbit})
                {
                    std::string lower = *src;
                    std::transform(lower.begin(), lower.end(), lower.begin(),
                                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
                    if (lower.find("</script") != std::string::npos)
                        throwError("writeHtmlReport: three.js source in '", dir,
                                   "' contains '</script' and cannot be inlined");
                }
            }
        }  // namespace

        void writeHtmlReport(const PlanRecord &record, const std::string &path)
        {
            validateRecord(record);
            std::string three, orbit;
            loadThreeJs(three, orbit);

            std::size_t treeShown = 0;
            const std::string data = buildData(record, treeShown);
            const std::string panel = buildPanel(record, treeShown);

            std::string title = "ompl_grasp plan";
            if (!record.panelTitle.empty())
                title = record.panelTitle;
            else if (!record.target.empty() || !record.planner.empty())
                title += ": " + record.target + (record.planner.empty() ? "" : " / " + record.planner);
            title += record.success ? " (success)" : " (failed)";

            std::string html;
            html.reserve(three.size() + orbit.size() + data.size() + panel.size() + 16384);
            html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
            html += htmlEscape(title);
            html += "</title>\n<style>";
            html += kStyle;
            html += "</style>\n<script>";
            html += kErrorHook;
            html += "</script>\n</head>\n<body data-status=\"loading\">\n";
            html += "<div id=\"view\"><noscript><p>This report needs JavaScript and WebGL.</p></noscript>"
                    "<p id=\"nogl\"></p></div>\n";
            html += "<div id=\"controls\"><button id=\"play\" type=\"button\">Pause</button>"
                    "<input id=\"slider\" type=\"range\" min=\"0\" max=\"0\" step=\"any\" value=\"0\">"
                    "<span id=\"time\"></span><span id=\"phase\"></span>"
                    "<label><input id=\"show-objects\" type=\"checkbox\" checked> scene</label>"
                    "<label><input id=\"show-grasp\" type=\"checkbox\" checked> contacts</label>"
                    "<label><input id=\"show-tree\" type=\"checkbox\" checked> tree</label></div>\n";
            html += "<div id=\"panel\">\n";
            html += panel;
            html += "</div>\n";
            html += "<script>/* three.js r111 (MIT license), inlined from libjs-three */\n";
            html += three;
            html += "\n</script>\n<script>/* three.js OrbitControls (MIT license) */\n";
            html += orbit;
            html += "\n</script>\n<script>var OMPL_GRASP_DATA = ";
            html += data;
            html += ";</script>\n<script>";
            html += kMain;
            html += "</script>\n</body>\n</html>\n";

            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            if (!out)
                throwError("writeHtmlReport: cannot write '", path, "': ", std::strerror(errno));
            out.write(html.data(), static_cast<std::streamsize>(html.size()));
            out.close();
            if (!out)
                throwError("writeHtmlReport: cannot write '", path, "': write failed");
        }
    }  // namespace tools
}  // namespace ompl_grasp
