/* ompl_grasp tools: the static parts of the HTML report page (style sheet and viewer script), kept apart from the
   C++ that builds the page's data and panel (HtmlReport.cpp). */
#ifndef OMPL_GRASP_TOOLS_HTML_REPORT_PAGE_H
#define OMPL_GRASP_TOOLS_HTML_REPORT_PAGE_H

namespace ompl_grasp
{
    namespace tools
    {
        namespace html_page
        {
            /** The page's CSS. */
            extern const char *const kStyle;
            /** Installed first in the head: any error (including a failed WebGL context) is recorded in the body's
                data-status attribute, which the headless render check reads. */
            extern const char *const kErrorHook;
            /** The viewer (three.js scene, playback, panel hooks); reads the global OMPL_GRASP_DATA. */
            extern const char *const kMain;
        }  // namespace html_page
    }  // namespace tools
}  // namespace ompl_grasp

#endif
