#include "RawExporter.h"

#include "GltfBinary.h"
#include "GltfExporter.h"
#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "core/Npy.h"
#include "data/Skeleton.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace ictus
{

namespace
{
/** Writes text rows through a buffer (printf-style), throwing on failure. */
class TextWriter
{
public:
    TextWriter (const std::string& temp, const std::string& shown) : sink (temp, shown) {}

    template<typename... Args>
    void print (const char* format, Args... args)
    {
        char text[64];
        const int n = std::snprintf (text, sizeof (text), format, args...);
        buffer.append (text, std::size_t (std::max (n, 0)));
        if (buffer.size() > (1 << 16))
            flush();
    }

    void append (const std::string& text) { buffer += text; }

    void close()
    {
        flush();
        sink.close();
    }

private:
    void flush()
    {
        sink.write (buffer.data(), buffer.size());
        buffer.clear();
    }

    gltfrig::FileSink sink;
    std::string buffer;
};
} // namespace

void exportNpy (const std::string& path, const Motion& motion)
{
    checkExportableMotion (motion, path);
    writeNpy (path, motion.xy.data(), { motion.frames, layout::joints, layout::coords });
}

void exportCsv (const std::string& path, const Motion& motion, const ExportControl& control)
{
    checkExportableMotion (motion, path);
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             TextWriter out (temp, path);
                             out.append ("time");
                             for (const char* name : skeleton::jointNames)
                                 out.append (std::string (",") + name + "_x," + name + "_y");
                             out.append ("\n");
                             for (int f = 0; f < motion.frames; ++f)
                             {
                                 if (f % 4096 == 0)
                                     control.update (double (f) / motion.frames, path);
                                 out.print ("%.6f", f / double (layout::motionFps));
                                 for (int j = 0; j < layout::joints; ++j)
                                     out.print (",%.9g,%.9g", double (motion.x (f, j)), double (motion.y (f, j)));
                                 out.append ("\n");
                             }
                             out.close();
                         });
    control.update (1.0, path);
}

void exportJson (const std::string& path, const Motion& motion, const ExportControl& control, const std::string& madeBy)
{
    checkExportableMotion (motion, path);
    writeFileAtomically (path,
                         [&] (const std::string& temp)
                         {
                             TextWriter out (temp, path);
                             out.append ("{\"format\": \"ictus-motion\", \"version\": 1, \"fps\": 30, ");
                             out.print ("\"frames\": %d, \"joints\": [", motion.frames);
                             for (int j = 0; j < layout::joints; ++j)
                                 out.append (std::string (j > 0 ? ", \"" : "\"") + skeleton::jointNames[std::size_t (j)]
                                             + "\"");
                             out.append ("],\n \"coordinates\": \"ConductorMotion100: x right, y down, shoulder width "
                                         "0.2, hip centre (0.5, 0.75)\",\n");
                             if (! madeBy.empty())
                                 out.append (" \"made_by\": " + madeBy + ",\n");
                             out.append (" \"motion\": [\n");
                             for (int f = 0; f < motion.frames; ++f)
                             {
                                 if (f % 4096 == 0)
                                     control.update (double (f) / motion.frames, path);
                                 out.append ("  [");
                                 for (int j = 0; j < layout::joints; ++j)
                                     out.print (j > 0 ? ", [%.9g, %.9g]" : "[%.9g, %.9g]", double (motion.x (f, j)),
                                                double (motion.y (f, j)));
                                 out.append (f + 1 < motion.frames ? "],\n" : "]\n");
                             }
                             out.append (" ]\n}\n");
                             out.close();
                         });
    control.update (1.0, path);
}

void exportMotion (const std::string& path, const Motion& motion, const ExportControl& control)
{
    const std::string ext = lowerExtension (path);
    if (ext == ".npy")
        exportNpy (path, motion);
    else if (ext == ".csv")
        exportCsv (path, motion, control);
    else if (ext == ".json")
        exportJson (path, motion, control);
    else if (ext == ".glb" || ext == ".gltf")
        exportGltf (path, motion, {}, control);
    else
        throw Error (path, "unknown motion file type", ".npy, .csv, .json, .glb or .gltf",
                     ext.empty() ? "no extension" : ext);
}

} // namespace ictus
