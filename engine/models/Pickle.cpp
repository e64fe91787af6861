#include "models/Pickle.h"

#include "ictus/Error.h"

#include <cstring>
#include <map>

namespace ictus
{

namespace
{
PickleValuePtr make (PickleValue::Kind kind)
{
    auto v = std::make_shared<PickleValue>();
    v->kind = kind;
    return v;
}

PickleValuePtr makeInt (int64_t i)
{
    auto v = make (PickleValue::Kind::integer);
    v->integer = i;
    return v;
}

PickleValuePtr makeText (PickleValue::Kind kind, std::string s)
{
    auto v = make (kind);
    v->text = std::move (s);
    return v;
}

torch::ScalarType storageType (const std::string& global, const std::string& path)
{
    static const std::map<std::string, torch::ScalarType> types {
        { "torch.FloatStorage", torch::kFloat }, { "torch.DoubleStorage", torch::kDouble },
        { "torch.HalfStorage", torch::kHalf },   { "torch.BFloat16Storage", torch::kBFloat16 },
        { "torch.LongStorage", torch::kLong },   { "torch.IntStorage", torch::kInt },
        { "torch.ShortStorage", torch::kShort }, { "torch.CharStorage", torch::kChar },
        { "torch.ByteStorage", torch::kByte },   { "torch.BoolStorage", torch::kBool }
    };
    const auto it = types.find (global);
    if (it == types.end())
        throw Error (path, "unsupported storage type " + global);
    return it->second;
}

std::vector<int64_t> intsOf (const PickleValue& tuple, const std::string& path)
{
    std::vector<int64_t> out;
    for (const auto& item : tuple.items)
    {
        if (item->kind != PickleValue::Kind::integer)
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

    PickleValuePtr run()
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
    std::vector<PickleValuePtr> stack;
    std::vector<size_t> marks;
    std::map<int64_t, PickleValuePtr> memo;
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

    std::string text (size_t n)
    {
        const auto* p = take (n);
        return std::string (reinterpret_cast<const char*> (p), n);
    }

    void push (PickleValuePtr v) { stack.push_back (std::move (v)); }

    PickleValuePtr pop()
    {
        if (stack.empty())
            fail ("stack underflow");
        auto v = stack.back();
        stack.pop_back();
        return v;
    }

    PickleValuePtr& top()
    {
        if (stack.empty())
            fail ("stack underflow");
        return stack.back();
    }

    std::vector<PickleValuePtr> popToMark()
    {
        if (marks.empty() || marks.back() > stack.size())
            fail ("MARK missing");
        std::vector<PickleValuePtr> items (stack.begin() + std::ptrdiff_t (marks.back()), stack.end());
        stack.resize (marks.back());
        marks.pop_back();
        return items;
    }

    PickleValuePtr tuple (std::vector<PickleValuePtr> items)
    {
        auto t = make (PickleValue::Kind::tuple);
        t->items = std::move (items);
        return t;
    }

    PickleValuePtr tupleOf (size_t n)
    {
        if (stack.size() < n)
            fail ("stack underflow");
        std::vector<PickleValuePtr> items (stack.end() - std::ptrdiff_t (n), stack.end());
        stack.resize (stack.size() - n);
        return tuple (std::move (items));
    }

    PickleValuePtr recall (int64_t key)
    {
        const auto it = memo.find (key);
        if (it == memo.end())
            fail ("memo key " + std::to_string (key) + " missing");
        return it->second;
    }

    void setItems (std::vector<PickleValuePtr> items)
    {
        auto dict = top();
        if (dict->kind != PickleValue::Kind::dict || items.size() % 2 != 0)
            fail ("SETITEMS on a non-dict");
        for (size_t i = 0; i < items.size(); i += 2)
            dict->entries.emplace_back (items[i], items[i + 1]);
    }

    void append (std::vector<PickleValuePtr> items)
    {
        auto list = top();
        if (list->kind != PickleValue::Kind::list)
            fail ("APPEND on a non-list");
        list->items.insert (list->items.end(), items.begin(), items.end());
    }

    PickleValuePtr floatValue()
    {
        uint64_t bits = 0;
        for (int i = 0; i < 8; ++i)
            bits = (bits << 8) | byte(); // BINFLOAT is big-endian
        auto v = make (PickleValue::Kind::real);
        std::memcpy (&v->real, &bits, 8);
        return v;
    }

    PickleValuePtr long1()
    {
        const auto n = byte();
        if (n > 8)
            fail ("integer wider than 64 bits");
        uint64_t v = littleEndian (n);
        if (n > 0 && n < 8 && (v >> (8 * n - 1)) & 1)
            v |= ~uint64_t (0) << (8 * n); // sign-extend
        return makeInt (int64_t (v));
    }

    torch::Tensor storage (const PickleValue& pid)
    {
        if (pid.kind != PickleValue::Kind::tuple || pid.items.size() < 5 || pid.items[0]->text != "storage")
            fail ("unsupported persistent id");
        const auto& key = pid.items[2]->text;
        if (const auto it = storages.find (key); it != storages.end())
            return it->second;
        const auto type = storageType (pid.items[1]->text, path);
        const auto numel = pid.items[4]->integer;
        auto [data, size] = reader.getRecord ("data/" + key);
        const auto element = int64_t (c10::elementSize (type)); // the size is checked before anything is allocated
        if (numel < 0 || numel > int64_t (size) / element || size_t (numel * element) != size)
            fail ("storage " + key + " holds " + std::to_string (size) + " bytes, not " + std::to_string (numel)
                  + " elements of " + std::to_string (element));
        auto t = torch::empty ({ numel }, torch::TensorOptions().dtype (type)); // CPU, whatever the tag said
        if (size > 0)
            std::memcpy (t.data_ptr(), data.get(), size);
        return storages[key] = t;
    }

    PickleValuePtr rebuildTensor (const PickleValue& args)
    {
        if (args.items.size() < 4 || args.items[0]->kind != PickleValue::Kind::tensor)
            fail ("_rebuild_tensor_v2 with unexpected arguments");
        const auto& base = args.items[0]->tensor;
        const auto offset = args.items[1]->integer;
        const auto sizes = intsOf (*args.items[2], path);
        const auto strides = intsOf (*args.items[3], path);
        if (sizes.size() != strides.size() || offset < 0 || offset > base.numel())
            fail ("tensor view outside its storage");
        // The view's last element must lie in the storage (found by tests/fuzz: sizes and strides of different
        // lengths were read past the end, a view of an empty storage was not checked, the sum could overflow).
        bool empty = false;
        for (size_t i = 0; i < sizes.size(); ++i)
            if (sizes[i] < 0 || strides[i] < 0)
                fail ("a tensor view with a negative size or stride");
            else
                empty = empty || sizes[i] == 0;
        int64_t last = offset;
        for (size_t i = 0; i < sizes.size() && ! empty; ++i)
            if (sizes[i] > 1 && strides[i] > (base.numel() - last) / (sizes[i] - 1))
                fail ("tensor view outside its storage");
            else
                last += (sizes[i] - 1) * strides[i];
        if (! empty && last >= base.numel())
            fail ("tensor view outside its storage");
        auto v = make (PickleValue::Kind::tensor);
        v->tensor = base.as_strided (sizes, strides, offset);
        return v;
    }

    PickleValuePtr reduce (const PickleValue& callable, const PickleValue& args)
    {
        const auto& name = callable.text;
        if (name == "collections.OrderedDict" || name == "builtins.dict")
            return make (PickleValue::Kind::dict);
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
        auto v = make (PickleValue::Kind::tensor);
        v->tensor = storage (*pid);
        push (v);
    }

    void step (uint8_t op)
    {
        switch (op)
        {
            case 0x80:
                byte();
                break; // PROTO
            case 0x95:
                take (8);
                break; // FRAME
            case '(':
                marks.push_back (stack.size());
                break; // MARK
            case '}':
                push (make (PickleValue::Kind::dict));
                break; // EMPTY_DICT
            case ']':
                push (make (PickleValue::Kind::list));
                break; // EMPTY_LIST
            case ')':
                push (tuple ({}));
                break; // EMPTY_TUPLE
            case 't':
                push (tuple (popToMark()));
                break; // TUPLE
            case 0x85:
                push (tupleOf (1));
                break; // TUPLE1
            case 0x86:
                push (tupleOf (2));
                break; // TUPLE2
            case 0x87:
                push (tupleOf (3));
                break; // TUPLE3
            case 'l':
            {
                auto l = make (PickleValue::Kind::list);
                l->items = popToMark();
                push (l);
                break;
            } // LIST
            case 'q':
                memo[byte()] = top();
                break; // BINPUT
            case 'r':
                memo[int64_t (littleEndian (4))] = top();
                break; // LONG_BINPUT
            case 0x94:
                memo[int64_t (memo.size())] = top();
                break; // MEMOIZE
            case 'h':
                push (recall (byte()));
                break; // BINGET
            case 'j':
                push (recall (int64_t (littleEndian (4))));
                break; // LONG_BINGET
            case 'X':
                push (makeText (PickleValue::Kind::string, text (littleEndian (4))));
                break; // BINUNICODE
            case 0x8c:
                push (makeText (PickleValue::Kind::string, text (byte())));
                break; // SHORT_BINUNICODE
            case 'T':
                push (makeText (PickleValue::Kind::string, text (littleEndian (4))));
                break; // BINSTRING
            case 'U':
                push (makeText (PickleValue::Kind::string, text (byte())));
                break; // SHORT_BINSTRING
            case 'J':
                push (makeInt (int32_t (littleEndian (4))));
                break; // BININT
            case 'K':
                push (makeInt (byte()));
                break; // BININT1
            case 'M':
                push (makeInt (int64_t (littleEndian (2))));
                break; // BININT2
            case 0x8a:
                push (long1());
                break; // LONG1
            case 'G':
                push (floatValue());
                break; // BINFLOAT
            case 'N':
                push (make (PickleValue::Kind::none));
                break; // NONE
            case 0x88:
            {
                auto b = make (PickleValue::Kind::boolean);
                b->integer = 1;
                push (b);
                break;
            } // NEWTRUE
            case 0x89:
                push (make (PickleValue::Kind::boolean));
                break; // NEWFALSE
            case 'c':
            {
                auto m = line();
                push (makeText (PickleValue::Kind::global, m + "." + line()));
                break;
            } // GLOBAL
            case 'R':
            {
                auto args = pop();
                auto f = pop();
                push (reduce (*f, *args));
                break;
            } // REDUCE
            case 'b':
                pop();
                break; // BUILD: state (e.g. _metadata) dropped
            case 'Q':
                persistentLoad();
                break; // BINPERSID
            case 's':
            {
                auto v = pop();
                auto k = pop();
                setItems ({ k, v });
                break;
            } // SETITEM
            case 'u':
                setItems (popToMark());
                break; // SETITEMS
            case 'a':
            {
                auto v = pop();
                append ({ v });
                break;
            } // APPEND
            case 'e':
                append (popToMark());
                break; // APPENDS
            case '0':
                pop();
                break; // POP
            default:
                fail ("unsupported pickle opcode 0x" + c10::str (std::hex, int (op)));
        }
    }
};
} // namespace

PickleValuePtr unpickle (caffe2::serialize::PyTorchStreamReader& reader, const std::string& path)
{
    return Unpickler (reader, path).run();
}

} // namespace ictus
