/* ompl_grasp tools: a self-contained HTML page showing one planning run in 3D (three.js). */
#include "HtmlReport.h"
#include "HtmlReportPage.h"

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
            html += html_page::kStyle;
            html += "</style>\n<script>";
            html += html_page::kErrorHook;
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
            html += html_page::kMain;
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
