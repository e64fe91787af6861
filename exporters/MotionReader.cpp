#include "MotionReader.h"

#include "ExportControl.h"
#include "core/Npy.h"
#include "data/Skeleton.h"
#include "ictus/Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace ictus
{

namespace
{
constexpr int valuesPerFrame = layout::joints * layout::coords;

Motion readNpyMotion (const std::string& path)
{
    const NpyArray array = readNpy (path);
    const auto& shape = array.shape();
    if (shape.size() != 3 || shape[1] != layout::joints || shape[2] != layout::coords)
        throw Error (path, "not a motion array", "(frames, 13, 2)", array.shapeText());
    Motion motion;
    motion.frames = int (shape[0]);
    motion.xy = array.toFloats();
    return motion;
}

/** What the file says of itself, where it says it, agrees with what it holds (ictus-motion version 1, the
    joints in COCO order, its frame count): a cut-off or hand-edited file is refused, not read as something else. */
void checkJsonHeader (const nlohmann::json& json, int frames, const std::string& path)
{
    if (json.contains ("format") && json["format"] != "ictus-motion")
        throw Error (path, "not an Ictus motion file", "\"format\": \"ictus-motion\"", json["format"].dump());
    if (json.contains ("version") && json["version"] != 1)
        throw Error (path, "a motion file version this Ictus does not read", "version 1", json["version"].dump());
    if (json.contains ("frames") && json["frames"] != frames)
        throw Error (path, "the file says " + json["frames"].dump() + " frames but holds " + std::to_string (frames)
                               + " (cut off?)");
    if (json.contains ("joints"))
    {
        auto expected = nlohmann::json::array();
        for (const char* name : skeleton::jointNames)
            expected.push_back (name);
        if (json["joints"] != expected)
            throw Error (path, "joints in another order or set", expected.dump(), json["joints"].dump());
    }
}

Motion readJsonMotion (const std::string& path)
{
    std::ifstream in (path);
    const auto json = nlohmann::json::parse (in, nullptr, false);
    if (json.is_discarded() || ! json.is_object())
        throw Error (path, "not a JSON motion file", "a JSON object", "text that does not parse as one");
    if (json.contains ("fps") && json["fps"] != layout::motionFps)
        throw Error (path, "motion at another frame rate", "30 fps", json["fps"].dump() + " fps");
    if (! json.contains ("motion") || ! json["motion"].is_array())
        throw Error (path, "no motion in the JSON file", "a \"motion\" array of frames", "none");
    Motion motion;
    for (const auto& frame : json["motion"])
    {
        if (! frame.is_array() || frame.size() != std::size_t (layout::joints))
            throw Error (path, "a frame of the wrong size at frame " + std::to_string (motion.frames), "13 joints",
                         frame.is_array() ? std::to_string (frame.size()) : frame.type_name());
        for (const auto& joint : frame)
        {
            if (! joint.is_array() || joint.size() != 2 || ! joint[0].is_number() || ! joint[1].is_number())
                throw Error (path, "a joint that is not [x, y] at frame " + std::to_string (motion.frames),
                             "two numbers", joint.dump());
            motion.xy.push_back (joint[0].get<float>());
            motion.xy.push_back (joint[1].get<float>());
        }
        ++motion.frames;
    }
    checkJsonHeader (json, motion.frames, path);
    return motion;
}

Motion readCsvMotion (const std::string& path)
{
    std::ifstream in (path);
    std::string line;
    if (! std::getline (in, line) || line.rfind ("time,", 0) != 0)
        throw Error (path, "not a motion CSV file", "a header starting \"time,nose_x\"",
                     line.empty() ? "an empty first line" : "\"" + line.substr (0, 40) + "\"");
    Motion motion;
    while (std::getline (in, line))
    {
        if (line.empty())
            continue;
        std::stringstream cells (line);
        std::string cell;
        int column = 0;
        for (; std::getline (cells, cell, ','); ++column)
        {
            char* end = nullptr;
            const float value = std::strtof (cell.c_str(), &end);
            if (end == cell.c_str())
                throw Error (path, "a cell that is not a number in row " + std::to_string (motion.frames + 1),
                             "a number", "\"" + cell + "\"");
            if (column > 0)
                motion.xy.push_back (value);
        }
        if (column != 1 + valuesPerFrame)
            throw Error (path, "a row of the wrong length (row " + std::to_string (motion.frames + 1) + ")",
                         "27 columns: time, then x and y of 13 joints", std::to_string (column));
        ++motion.frames;
    }
    return motion;
}
} // namespace

Motion readMotionFile (const std::string& path)
{
    if (! std::filesystem::exists (path))
        throw Error (path, "no such motion file");
    if (! std::filesystem::is_regular_file (path))
        throw Error (path, "not a motion file: a folder or a device, not a regular file");
    const std::string ext = lowerExtension (path);
    Motion motion;
    if (ext == ".npy")
        motion = readNpyMotion (path);
    else if (ext == ".json")
        motion = readJsonMotion (path);
    else if (ext == ".csv")
        motion = readCsvMotion (path);
    else
        throw Error (path, "unknown motion file type", ".npy, .json or .csv", ext.empty() ? "no extension" : ext);
    if (motion.frames <= 0)
        throw Error (path, "the motion file holds no frames");
    for (std::size_t i = 0; i < motion.xy.size(); ++i)
        if (! std::isfinite (motion.xy[i]))
            throw Error (path, "a non-finite coordinate at frame " + std::to_string (i / valuesPerFrame) + ", joint "
                                   + std::to_string ((i / layout::coords) % layout::joints));
    return motion;
}

} // namespace ictus
