#pragma once

// What the HTML report pages share: one self-contained page (style, script and data inline; no network), the
// motion as compact JSON, the music's source, and the player's controls. The script and style are in ReportScript.cpp.

#include "ictus/Types.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace ictus::cli
{

/** The pages' style sheet (CSS). */
const char* reportStyle();

/** The pages' script: the transport, the conductor canvas, timelines, plots and sortable tables, built from the
    data. */
const char* reportScript();

/** The start of a page up to and including <body>: title, style and script. */
std::string pageStart (const std::string& title);

/** The end of a page: the data the script draws (a JSON script element), the error list and the status line the
    tests read ("errors=0 t=1.234 frame=37 clock=audio figures=x,y,w,h;..."), </body></html>. */
std::string pageEnd (const nlohmann::json& data);

/** A motion as the script reads it: {"fps", "frames", "xy"}, xy frames x 13 x (x, y) in integer 1/10000ths. */
nlohmann::json motionData (const Motion& motion);

/** Times in seconds, rounded to the millisecond. */
nlohmann::json secondsData (const std::vector<double>& seconds);

/** The <audio> element's src for a page at pagePath playing audioFile: the file's path relative to the page
    (percent-encoded), or with embed the whole file as a base64 data: URI. */
std::string audioSource (const std::string& audioFile, const std::string& pagePath, bool embed);

/** A play button, the time and a note line with the given id prefix ("<id>-play", "<id>-time", "<id>-note"), and,
    when audioSrc is not empty, the <audio> element "<id>-audio" with its controls. */
std::string transportControls (const std::string& id, const std::string& audioSrc = {});

/** The transport the script builds for those controls: its duration, the music's start in the audio file and its
    views. */
nlohmann::json transportData (const std::string& id, double duration, bool audio, double offset, bool primary);

/** A number for a table cell: `digits` significant digits, an en dash when not finite. */
std::string cellNumber (double v, int digits = 4);

} // namespace ictus::cli
