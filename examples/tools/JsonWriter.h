/* ompl_grasp tools: the JSON form of a planning run (schema: docs/CLI.md). */
#ifndef OMPL_GRASP_EXAMPLES_TOOLS_JSON_WRITER_H
#define OMPL_GRASP_EXAMPLES_TOOLS_JSON_WRITER_H

#include <string>

#include "tools/PlanRecord.h"

namespace ompl_grasp
{
    namespace tools
    {
        /** \brief JSON text of \a record (schema version 1, docs/CLI.md): inputs, outcome, timing breakdown,
            grasp (states, hand joints by name, preshape, contacts in the world frame W), the executed path and
            the execution durations. Units: s, rad, m. Non-finite numbers become null. \a indent < 0 gives one
            line. */
        std::string planRecordToJson(const PlanRecord &record, int indent = 2);

        /** \brief Write planRecordToJson(record) to \a path. Throws ompl_grasp::Error naming the file if it
            cannot be written. */
        void writeJsonFile(const PlanRecord &record, const std::string &path);

        /** \brief Write \a text to \a path (truncating). Throws ompl_grasp::Error naming the file on failure. */
        void writeTextFile(const std::string &path, const std::string &text);
    }  // namespace tools
}  // namespace ompl_grasp

#endif
