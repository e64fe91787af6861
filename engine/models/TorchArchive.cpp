#include "models/TorchArchive.h"

#include "core/Error.h"

#include <caffe2/serialize/inline_container.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <memory>

namespace ictus
{

namespace
{
/** One value of the pickle machine. Containers are shared so that memo references see later SETITEMS. */
struct Value
{
    enum class Kind { none, boolean, integer, real, string, tuple, list, dict, global, tensor };
    Kind kind = Kind::none;
    int64_t integer = 0;
    double real = 0.0;
    std::string text; ///< a string, or a global's "module.name"
    std::vector<std::shared_ptr<Value>> items;
    std::vector<std::pair<std::shared_ptr<Value>, std::shared_ptr<Value>>> entries;
    torch::Tensor tensor;
};
using ValuePtr = std::shared_ptr<Value>;

ValuePtr make (Value::Kind kind)
{
    auto v = std::make_shared<Value>();
    v->kind = kind;
    return v;
}

ValuePtr makeInt (int64_t i)
{
    auto v = make (Value::Kind::integer);
    v->integer = i;
    return v;
}

ValuePtr makeText (Value::Kind kind, std::string s)
{
    auto v = make (kind);
    v->text = std::move (s);
    return v;
}

torch::ScalarType storageType (const std::string& global, const std::string& path)
{
    static const std::map<std::string, torch::ScalarType> types {
        { "torch.FloatStorage", torch::kFloat }, { "torch.DoubleStorage", torch::kDouble }, { "torch.HalfStorage", torch::kHalf },
        { "torch.BFloat16Storage", torch::kBFloat16 }, { "torch.LongStorage", torch::kLong }, { "torch.IntStorage", torch::kInt },
        { "torch.ShortStorage", torch::kShort }, { "torch.CharStorage", torch::kChar }, { "torch.ByteStorage", torch::kByte },
        { "torch.BoolStorage", torch::kBool } };
    const auto it = types.find (global);
    if (it == types.end())
        throw Error (path, "unsupported storage type " + global);
    return it->second;
}

std::vector<int64_t> intsOf (const Value& tuple, const std::string& path)
{
    std::vector<int64_t> out;
    for (const auto& item : tuple.items)
    {
        if (item->kind != Value::Kind::integer)
            throw Error (path, "tensor size or stride is not an int tuple");
        out.push_back (item->integer);
    }
    return out;
}

/** The pickle machine for the subset of opcodes torch.save writes for state dicts (protocols 2 to 4). */
class Unpickler
{
public:
    Unpickler (caffe2::serialize::PyTorchStreamReader& archiveReader, const std::string& filePath)
        : reader (archiveReader), path (filePath)
    {
        auto [data, size] = reader.getRecord ("data.pkl");
        pickle = std::move (data);
        bytes = static_cast<const uint8_t*> (pickle.get());
        length = size;
    }

    ValuePtr run()
    {
        while (true)
        {
            const uint8_t op = byte();
            if (op == '.')
                return pop();
            step (op);
        }
    }

private:
    caffe2::serialize::PyTorchStreamReader& reader;
    std::string path;
    at::DataPtr pickle;
    const uint8_t* bytes = nullptr;
    size_t length = 0, pos = 0;
    std::vector<ValuePtr> stack;
    std::vector<size_t> marks;
    std::map<int64_t, ValuePtr> memo;
    std::map<std::string, torch::Tensor> storages;

    [[noreturn]] void fail (const std::string& problem) const { throw Error (path, "data.pkl: " + problem); }

    const uint8_t* take (size_t n)
    {
        if (pos + n > length)
            fail ("truncated pickle");
        const auto* p = bytes + pos;
        pos += n;
        return p;
    }

    uint8_t byte() { return *take (1); }

    uint64_t littleEndian (size_t n)
    {
        const auto* p = take (n);
        uint64_t v = 0;
        for (size_t i = 0; i < n; ++i)
            v |= uint64_t (p[i]) << (8 * i);
        return v;
    }

    std::string line()
    {
        std::string s;
        for (char c = char (byte()); c != '\n'; c = char (byte()))
            s += c;
        return s;
    }

    std::string text (size_t n) { const auto* p = take (n); return std::string (reinterpret_cast<const char*> (p), n); }

    void push (ValuePtr v) { stack.push_back (std::move (v)); }

    ValuePtr pop()
    {
        if (stack.empty())
            fail ("stack underflow");
        auto v = stack.back();
        stack.pop_back();
        return v;
    }

    ValuePtr& top()
    {
        if (stack.empty())
            fail ("stack underflow");
        return stack.back();
    }

    std::vector<ValuePtr> popToMark()
    {
        if (marks.empty() || marks.back() > stack.size())
            fail ("MARK missing");
        std::vector<ValuePtr> items (stack.begin() + std::ptrdiff_t (marks.back()), stack.end());
        stack.resize (marks.back());
        marks.pop_back();
        return items;
    }

    ValuePtr tuple (std::vector<ValuePtr> items)
    {
        auto t = make (Value::Kind::tuple);
        t->items = std::move (items);
        return t;
    }

    ValuePtr tupleOf (size_t n)
    {
        if (stack.size() < n)
            fail ("stack underflow");
        std::vector<ValuePtr> items (stack.end() - std::ptrdiff_t (n), stack.end());
        stack.resize (stack.size() - n);
        return tuple (std::move (items));
    }

    ValuePtr recall (int64_t key)
    {
        const auto it = memo.find (key);
        if (it == memo.end())
            fail ("memo key " + std::to_string (key) + " missing");
        return it->second;
    }

    void setItems (std::vector<ValuePtr> items)
    {
        auto dict = top();
        if (dict->kind != Value::Kind::dict || items.size() % 2 != 0)
            fail ("SETITEMS on a non-dict");
        for (size_t i = 0; i < items.size(); i += 2)
            dict->entries.emplace_back (items[i], items[i + 1]);
    }

    void append (std::vector<ValuePtr> items)
    {
        auto list = top();
        if (list->kind != Value::Kind::list)
            fail ("APPEND on a non-list");
        list->items.insert (list->items.end(), items.begin(), items.end());
    }

    ValuePtr floatValue()
    {
        uint64_t bits = 0;
        for (int i = 0; i < 8; ++i)
            bits = (bits << 8) | byte(); // BINFLOAT is big-endian
        auto v = make (Value::Kind::real);
        std::memcpy (&v->real, &bits, 8);
        return v;
    }

    ValuePtr long1()
    {
        const auto n = byte();
        if (n > 8)
            fail ("integer wider than 64 bits");
        uint64_t v = littleEndian (n);
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1)
            v |= ~uint64_t (0) << (8 * n); // sign-extend
        return makeInt (int64_t (v));
    }

    torch::Tensor storage (const Value& pid)
    {
        if (pid.kind != Value::Kind::tuple || pid.items.size() < 5 || pid.items[0]->text != "storage")
            fail ("unsupported persistent id");
        const auto& key = pid.items[2]->text;
        if (const auto it = storages.find (key); it != storages.end())
            return it->second;
        const auto type = storageType (pid.items[1]->text, path);
        const auto numel = pid.items[4]->integer;
        auto [data, size] = reader.getRecord ("data/" + key);
        auto t = torch::empty ({ numel }, torch::TensorOptions().dtype (type)); // CPU, whatever the tag said
        if (size != size_t (t.nbytes()))
            fail ("storage " + key + " holds " + std::to_string (size) + " bytes, expected " + std::to_string (t.nbytes()));
        std::memcpy (t.data_ptr(), data.get(), size);
        return storages[key] = t;
    }

    ValuePtr rebuildTensor (const Value& args)
    {
        if (args.items.size() < 4 || args.items[0]->kind != Value::Kind::tensor)
            fail ("_rebuild_tensor_v2 with unexpected arguments");
        const auto& base = args.items[0]->tensor;
        const auto offset = args.items[1]->integer;
        const auto sizes = intsOf (*args.items[2], path);
        const auto strides = intsOf (*args.items[3], path);
        int64_t last = offset;
        for (size_t i = 0; i < sizes.size(); ++i)
            last += (sizes[i] - 1) * strides[i];
        if (sizes.size() != strides.size() || offset < 0 || (base.numel() > 0 && last >= base.numel()))
            fail ("tensor view outside its storage");
        auto v = make (Value::Kind::tensor);
        v->tensor = base.as_strided (sizes, strides, offset);
        return v;
    }

    ValuePtr reduce (const Value& callable, const Value& args)
    {
        const auto& name = callable.text;
        if (name == "collections.OrderedDict" || name == "builtins.dict")
            return make (Value::Kind::dict);
        if (name == "torch._utils._rebuild_tensor_v2")
            return rebuildTensor (args);
        if ((name == "torch._utils._rebuild_parameter" || name == "torch._utils._rebuild_parameter_with_state")
            && ! args.items.empty())
            return args.items[0];
        fail ("unsupported global " + name);
    }

    void persistentLoad()
    {
        const auto pid = pop();
        auto v = make (Value::Kind::tensor);
        v->tensor = storage (*pid);
        push (v);
    }

    void step (uint8_t op)
    {
        switch (op)
        {
            case 0x80: byte(); break;                                     // PROTO
            case 0x95: take (8); break;                                   // FRAME
            case '(': marks.push_back (stack.size()); break;              // MARK
            case '}': push (make (Value::Kind::dict)); break;             // EMPTY_DICT
            case ']': push (make (Value::Kind::list)); break;             // EMPTY_LIST
            case ')': push (tuple ({})); break;                           // EMPTY_TUPLE
            case 't': push (tuple (popToMark())); break;                  // TUPLE
            case 0x85: push (tupleOf (1)); break;                         // TUPLE1
            case 0x86: push (tupleOf (2)); break;                         // TUPLE2
            case 0x87: push (tupleOf (3)); break;                         // TUPLE3
            case 'l': { auto l = make (Value::Kind::list); l->items = popToMark(); push (l); break; } // LIST
            case 'q': memo[byte()] = top(); break;                        // BINPUT
            case 'r': memo[int64_t (littleEndian (4))] = top(); break;    // LONG_BINPUT
            case 0x94: memo[int64_t (memo.size())] = top(); break;        // MEMOIZE
            case 'h': push (recall (byte())); break;                      // BINGET
            case 'j': push (recall (int64_t (littleEndian (4)))); break;  // LONG_BINGET
            case 'X': push (makeText (Value::Kind::string, text (littleEndian (4)))); break; // BINUNICODE
            case 0x8c: push (makeText (Value::Kind::string, text (byte()))); break;          // SHORT_BINUNICODE
            case 'T': push (makeText (Value::Kind::string, text (littleEndian (4)))); break; // BINSTRING
            case 'U': push (makeText (Value::Kind::string, text (byte()))); break;           // SHORT_BINSTRING
            case 'J': push (makeInt (int32_t (littleEndian (4)))); break; // BININT
            case 'K': push (makeInt (byte())); break;                     // BININT1
            case 'M': push (makeInt (int64_t (littleEndian (2)))); break; // BININT2
            case 0x8a: push (long1()); break;                             // LONG1
            case 'G': push (floatValue()); break;                         // BINFLOAT
            case 'N': push (make (Value::Kind::none)); break;             // NONE
            case 0x88: { auto b = make (Value::Kind::boolean); b->integer = 1; push (b); break; } // NEWTRUE
            case 0x89: push (make (Value::Kind::boolean)); break;         // NEWFALSE
            case 'c': { auto m = line(); push (makeText (Value::Kind::global, m + "." + line())); break; } // GLOBAL
            case 'R': { auto args = pop(); auto f = pop(); push (reduce (*f, *args)); break; }            // REDUCE
            case 'b': pop(); break;                                       // BUILD: state (e.g. _metadata) dropped
            case 'Q': persistentLoad(); break;                            // BINPERSID
            case 's': { auto v = pop(); auto k = pop(); setItems ({ k, v }); break; } // SETITEM
            case 'u': setItems (popToMark()); break;                      // SETITEMS
            case 'a': { auto v = pop(); append ({ v }); break; }          // APPEND
            case 'e': append (popToMark()); break;                        // APPENDS
            case '0': pop(); break;                                       // POP
            default: fail ("unsupported pickle opcode 0x" + c10::str (std::hex, int (op)));
        }
    }
};

std::string keyText (const Value& key)
{
    if (key.kind == Value::Kind::integer)
        return std::to_string (key.integer);
    return key.text;
}

std::string joined (const std::string& prefix, const std::string& key)
{
    return prefix.empty() ? key : prefix + "." + key;
}

void flatten (const Value& v, const std::string& key, TorchArchive& out)
{
    switch (v.kind)
    {
        case Value::Kind::dict:
            for (const auto& [k, item] : v.entries)
                flatten (*item, joined (key, keyText (*k)), out);
            break;
        case Value::Kind::list:
        case Value::Kind::tuple:
            for (size_t i = 0; i < v.items.size(); ++i)
                flatten (*v.items[i], joined (key, std::to_string (i)), out);
            break;
        case Value::Kind::tensor: out.tensors.emplace_back (key, v.tensor); break;
        case Value::Kind::none: out.scalars.emplace_back (key, std::monostate {}); break;
        case Value::Kind::boolean: out.scalars.emplace_back (key, v.integer != 0); break;
        case Value::Kind::integer: out.scalars.emplace_back (key, v.integer); break;
        case Value::Kind::real: out.scalars.emplace_back (key, v.real); break;
        case Value::Kind::string: out.scalars.emplace_back (key, v.text); break;
        case Value::Kind::global: break;
    }
}
} // namespace

bool TorchArchive::hasTensor (const std::string& key) const
{
    for (const auto& [name, t] : tensors)
        if (name == key)
            return true;
    return false;
}

const torch::Tensor& TorchArchive::tensor (const std::string& key) const
{
    for (const auto& [name, t] : tensors)
        if (name == key)
            return t;
    throw Error (path, "no tensor named '" + key + "'");
}

const ArchiveScalar* TorchArchive::scalar (const std::string& key) const
{
    for (const auto& [name, s] : scalars)
        if (name == key)
            return &s;
    return nullptr;
}

int64_t TorchArchive::integer (const std::string& key) const
{
    const auto* s = scalar (key);
    if (s == nullptr || ! std::holds_alternative<int64_t> (*s))
        throw Error (path, "no integer named '" + key + "'");
    return std::get<int64_t> (*s);
}

std::vector<std::pair<std::string, torch::Tensor>> TorchArchive::tensorsUnder (const std::string& prefix) const
{
    std::vector<std::pair<std::string, torch::Tensor>> out;
    for (const auto& [name, t] : tensors)
        if (name.compare (0, prefix.size(), prefix) == 0)
            out.emplace_back (name.substr (prefix.size()), t);
    return out;
}

TorchArchive readTorchArchive (const std::string& path)
{
    if (! std::filesystem::is_regular_file (path))
        throw Error (path, "no such file");
    std::unique_ptr<caffe2::serialize::PyTorchStreamReader> reader;
    try
    {
        reader = std::make_unique<caffe2::serialize::PyTorchStreamReader> (path);
    }
    catch (const c10::Error&)
    {
        throw Error (path, "not a PyTorch zip checkpoint (torch.save with the zip format, PyTorch >= 1.6)");
    }
    TorchArchive archive;
    archive.path = path;
    try
    {
        Unpickler unpickler (*reader, path);
        flatten (*unpickler.run(), {}, archive);
    }
    catch (const c10::Error& e)
    {
        throw Error (path, std::string ("unreadable record: ") + e.what_without_backtrace());
    }
    return archive;
}

} // namespace ictus
