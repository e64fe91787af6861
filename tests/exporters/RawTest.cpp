#include "ExporterTestSupport.h"
#include "RawExporter.h"
#include "TestMotion.h"
#include "ictus/Error.h"
#include "core/Npy.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

using namespace ictus;

TEST (RawExport, NpyHasTheConductorMotion100Layout)
{
    const std::string path = test::tempDir ("raw-npy") + "/motion.npy";
    const Motion motion = test::conductingMotion (33);
    exportNpy (path, motion);
    const NpyArray array = readNpy (path, false);
    EXPECT_EQ (array.shape(), (std::vector<int64_t> { 33, 13, 2 }));
    EXPECT_EQ (array.toFloats(), motion.xy);
}

TEST (RawExport, CsvHasTimeThenXyPerNamedJoint)
{
    const std::string path = test::tempDir ("raw-csv") + "/motion.csv";
    const Motion motion = test::conductingMotion (31);
    exportCsv (path, motion);
    std::ifstream in (path);
    std::string header, line;
    std::getline (in, header);
    EXPECT_EQ (header.substr (0, 26), "time,nose_x,nose_y,left_ey");
    EXPECT_NE (header.find ("right_hip_y"), std::string::npos);
    int rows = 0;
    std::vector<double> last;
    while (std::getline (in, line))
    {
        ++rows;
        std::stringstream cells (line);
        std::string cell;
        last.clear();
        while (std::getline (cells, cell, ','))
            last.push_back (std::stod (cell));
    }
    EXPECT_EQ (rows, 31);
    ASSERT_EQ (last.size(), 27u);
    EXPECT_NEAR (last[0], 1.0, 1e-9);
    EXPECT_FLOAT_EQ (float (last[1 + 2 * 9 + 1]), motion.y (30, 9));
}

TEST (RawExport, JsonParsesAndRoundTripsExactly)
{
    const std::string path = test::tempDir ("raw-json") + "/motion.json";
    const Motion motion = test::conductingMotion (12);
    exportJson (path, motion);
    std::ifstream in (path);
    const nlohmann::json json = nlohmann::json::parse (in);
    EXPECT_EQ (json["fps"], 30);
    EXPECT_EQ (json["frames"], 12);
    EXPECT_EQ (json["joints"][9], "left_wrist");
    ASSERT_EQ (json["motion"].size(), 12u);
    for (int f = 0; f < 12; ++f)
        for (int j = 0; j < 13; ++j)
        {
            EXPECT_EQ (json["motion"][f][j][0].get<float>(), motion.x (f, j));
            EXPECT_EQ (json["motion"][f][j][1].get<float>(), motion.y (f, j));
        }
}

TEST (RawExport, BadInputThrowsAndLeavesNoFile)
{
    const std::string dir = test::tempDir ("raw-bad");
    Motion nan = test::conductingMotion (5);
    nan.xy[3] = std::numeric_limits<float>::infinity();
    for (const char* name : { "a.npy", "a.csv", "a.json", "a.glb" })
    {
        EXPECT_THROW (exportMotion (dir + "/" + name, Motion {}), Error) << name;
        EXPECT_THROW (exportMotion (dir + "/" + name, nan), Error) << name;
        EXPECT_THROW (exportMotion (dir + "/missing/" + name, test::conductingMotion (5)), Error) << name;
    }
    EXPECT_THROW (exportMotion (dir + "/a.bvh", test::conductingMotion (5)), Error);
    EXPECT_EQ (test::entriesIn (dir), 0);
}
