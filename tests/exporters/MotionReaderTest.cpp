#include "ExporterTestSupport.h"
#include "MotionReader.h"
#include "RawExporter.h"
#include "TestMotion.h"
#include "core/Npy.h"
#include "ictus/Error.h"

#include <fstream>
#include <limits>

using namespace ictus;

namespace
{
/** The message readMotionFile throws for a file (empty when it reads). */
std::string readError (const std::string& path)
{
    try
    {
        readMotionFile (path);
    }
    catch (const Error& e)
    {
        return e.what();
    }
    return {};
}

void writeText (const std::string& path, const std::string& text)
{
    std::ofstream (path) << text;
}
} // namespace

TEST (MotionReader, ReadsBackEveryRawLayoutTheExportersWriteExactly)
{
    const std::string dir = test::tempDir ("motion-reader");
    const Motion motion = test::conductingMotion (37);
    for (const char* name : { "m.npy", "m.json", "m.csv" })
    {
        exportMotion (dir + "/" + name, motion);
        const Motion read = readMotionFile (dir + "/" + name);
        EXPECT_EQ (read.frames, 37) << name;
        EXPECT_EQ (read.xy, motion.xy) << name;
    }
}

TEST (MotionReader, ReadsFloat64ArraysAsConductorMotion100MayStoreThem)
{
    const std::string path = test::tempDir ("motion-reader-f64") + "/motion.npy";
    const Motion motion = test::conductingMotion (9);
    const std::vector<double> values (motion.xy.begin(), motion.xy.end());
    writeNpy (path, values.data(), { 9, 13, 2 });
    EXPECT_EQ (readMotionFile (path).xy, motion.xy);
}

TEST (MotionReader, RejectsWhatIsNotMotionNamingTheFileAndTheProblem)
{
    const std::string dir = test::tempDir ("motion-reader-bad");
    const Motion motion = test::conductingMotion (4);
    writeNpy (dir + "/shape.npy", motion.xy.data(), { 4, 26 });
    Motion nan = motion;
    nan.xy[2 * 13 * 2 + 2 * 5 + 1] = std::numeric_limits<float>::quiet_NaN(); // frame 2, joint 5, y
    writeNpy (dir + "/nan.npy", nan.xy.data(), { 4, 13, 2 });
    writeText (dir + "/rate.json", "{\"fps\": 25, \"motion\": []}");
    writeText (dir + "/empty.json", "{\"fps\": 30, \"motion\": []}");
    writeText (dir + "/joints.json", "{\"motion\": [[[0.5, 0.5]]]}");
    writeText (dir + "/text.json", "not json");
    writeText (dir + "/short.csv", "time,nose_x\n0,0.5\n");
    writeText (dir + "/header.csv", "0,0.5\n");
    writeText (dir + "/m.bvh", "HIERARCHY\n");
    std::string joints13 = "[";
    for (int j = 0; j < 13; ++j)
        joints13 += std::string (j > 0 ? ", " : "") + "[0.5, 0.5]";
    joints13 += "]";
    writeText (dir + "/cut.json",
               "{\"format\": \"ictus-motion\", \"version\": 1, \"frames\": 999, \"motion\": [" + joints13 + "]}");
    writeText (dir + "/later.json", "{\"format\": \"ictus-motion\", \"version\": 99, \"motion\": [" + joints13 + "]}");
    writeText (dir + "/other.json", "{\"format\": \"bvh-ish\", \"motion\": [" + joints13 + "]}");
    writeText (dir + "/order.json", "{\"joints\": [\"right_ear\"], \"motion\": [" + joints13 + "]}");
    const std::pair<const char*, const char*> cases[] = {
        { "shape.npy", "expected (frames, 13, 2), got (4, 26)" },
        { "nan.npy", "non-finite coordinate at frame 2, joint 5" },
        { "rate.json", "expected 30 fps, got 25 fps" },
        { "empty.json", "holds no frames" },
        { "joints.json", "expected 13 joints, got 1" },
        { "text.json", "not a JSON motion file" },
        { "short.csv", "expected 27 columns" },
        { "header.csv", "not a motion CSV file" },
        { "m.bvh", "unknown motion file type" },
        { "cut.json", "the file says 999 frames but holds 1" },
        { "later.json", "a motion file version this Ictus does not read" },
        { "other.json", "not an Ictus motion file" },
        { "order.json", "joints in another order or set" },
        { "missing.npy", "no such motion file" },
    };
    for (const auto& [name, problem] : cases)
    {
        const auto message = readError (dir + "/" + name);
        EXPECT_NE (message.find (dir + "/" + name), std::string::npos) << message;
        EXPECT_NE (message.find (problem), std::string::npos) << name << ": " << message;
    }
}
