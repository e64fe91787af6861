#include "report/ReportPage.h"
#include "report/HtmlReport.h"
#include "ictus/Error.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace fs = std::filesystem;

namespace ictus::cli
{

namespace
{
std::string base64 (const std::string& bytes)
{
    static const char* const alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve ((bytes.size() + 2) / 3 * 4);
    for (std::size_t i = 0; i < bytes.size(); i += 3)
    {
        const auto b = [&] (std::size_t k)
        { return i + k < bytes.size() ? unsigned (static_cast<unsigned char> (bytes[i + k])) : 0u; };
        const unsigned v = b (0) << 16 | b (1) << 8 | b (2);
        out += alphabet[v >> 18 & 63];
        out += alphabet[v >> 12 & 63];
        out += i + 1 < bytes.size() ? alphabet[v >> 6 & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[v & 63] : '=';
    }
    return out;
}

std::string mimeType (const fs::path& file)
{
    auto ext = file.extension().string();
    std::transform (ext.begin(), ext.end(), ext.begin(), [] (unsigned char c) { return char (std::tolower (c)); });
    if (ext == ".ogg" || ext == ".oga" || ext == ".opus")
        return "audio/ogg";
    if (ext == ".mp3")
        return "audio/mpeg";
    if (ext == ".wav")
        return "audio/wav";
    if (ext == ".flac")
        return "audio/flac";
    if (ext == ".m4a" || ext == ".mp4" || ext == ".aac")
        return "audio/mp4";
    if (ext == ".webm")
        return "audio/webm";
    return "application/octet-stream";
}

/** A path as a relative URL: every byte but unreserved ones and '/' percent-encoded. */
std::string urlPath (const std::string& path)
{
    std::ostringstream s;
    for (unsigned char c : path)
        if (std::isalnum (c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~')
            s << c;
        else
            s << '%' << "0123456789ABCDEF"[c >> 4] << "0123456789ABCDEF"[c & 15];
    return s.str();
}
} // namespace

std::string pageStart (const std::string& title)
{
    return "<!doctype html><html lang='en'><head><meta charset='utf-8'><meta name='viewport' "
           "content='width=device-width'><title>"
           + escapeHtml (title) + "</title><style>" + reportStyle() + "</style><script>" + reportScript()
           + "</script></head><body>";
}

std::string pageEnd (const nlohmann::json& data)
{
    auto json = data.dump();
    for (std::size_t at = json.find ("</"); at != std::string::npos; at = json.find ("</", at + 3))
        json.replace (at, 2, "<\\/");
    return "<ol id='ictus-errors' hidden></ol><pre id='ictus-status' hidden>errors=0</pre><script "
           "type='application/json' id='ictus-data'>"
           + json + "</script></body></html>\n";
}

nlohmann::json motionData (const Motion& motion)
{
    std::vector<int> xy (motion.xy.size());
    std::transform (motion.xy.begin(), motion.xy.end(), xy.begin(),
                    [] (float v) { return int (std::lround (double (v) * 1e4)); });
    return { { "fps", layout::motionFps }, { "frames", motion.frames }, { "xy", xy } };
}

nlohmann::json secondsData (const std::vector<double>& seconds)
{
    auto out = nlohmann::json::array();
    for (double t : seconds)
        out.push_back (std::round (t * 1000.0) / 1000.0);
    return out;
}

std::string audioSource (const std::string& audioFile, const std::string& pagePath, bool embed)
{
    if (embed)
    {
        std::ifstream in (audioFile, std::ios::binary);
        if (! in)
            throw Error (audioFile, "cannot read the audio to embed in the report");
        const std::string bytes ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char>());
        return "data:" + mimeType (audioFile) + ";base64," + base64 (bytes);
    }
    const auto page = fs::absolute (pagePath).parent_path(), audio = fs::absolute (audioFile);
    std::error_code error;
    const auto relative = fs::relative (audio, page, error);
    return error || relative.empty() ? "file://" + urlPath (audio.generic_string())
                                     : urlPath (relative.generic_string());
}

std::string transportControls (const std::string& id, const std::string& audioSrc)
{
    std::string h = "<div class='transport'><button id='" + id
                    + "-play' type='button'>Play</button><span class='time' id='" + id + "-time'></span>";
    if (! audioSrc.empty())
        h += "<audio id='" + id + "-audio' controls preload='auto' src='" + escapeHtml (audioSrc) + "'></audio>";
    return h + "<span class='note' id='" + id + "-note'></span></div>";
}

nlohmann::json transportData (const std::string& id, double duration, bool audio, double offset, bool primary)
{
    nlohmann::json t = { { "button", id + "-play" },
                         { "time", id + "-time" },
                         { "note", id + "-note" },
                         { "duration", duration },
                         { "offset", offset },
                         { "primary", primary },
                         { "views", nlohmann::json::array() } };
    if (audio)
        t["audio"] = id + "-audio";
    return t;
}

std::string cellNumber (double v, int digits)
{
    if (! std::isfinite (v))
        return "&ndash;";
    std::ostringstream s;
    s.precision (digits);
    s << v;
    return s.str();
}

} // namespace ictus::cli
