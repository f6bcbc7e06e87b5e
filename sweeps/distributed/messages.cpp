#include "sweeps/distributed/messages.hpp"

#include <cstring>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

namespace ctrlsweep::distributed {
namespace {

// Format version and the sizes a message depends on: a rank built differently is
// refused by its first message instead of misread.
constexpr std::uint32_t kFormat = 1;
constexpr std::uint32_t kLayout = (sizeof(double) << 24) | (sizeof(long) << 16) | (sizeof(long long) << 8) | sizeof(int);

class Writer {
 public:
  explicit Writer(MessageTag tag, std::size_t expected_size = 64) {
    bytes_.reserve(expected_size);  // one allocation: growing a multi-MB buffer cost more than the encoding
    put(kFormat);
    put(kLayout);
    put(static_cast<std::int32_t>(tag));
  }
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::byte*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put_text(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    const auto* p = reinterpret_cast<const std::byte*>(text.data());
    bytes_.insert(bytes_.end(), p, p + text.size());
  }
  void put_doubles(const std::vector<double>& values) {
    put(static_cast<std::uint64_t>(values.size()));
    const auto* p = reinterpret_cast<const std::byte*>(values.data());
    bytes_.insert(bytes_.end(), p, p + values.size() * sizeof(double));
  }
  std::vector<std::byte> take() { return std::move(bytes_); }

 private:
  std::vector<std::byte> bytes_;
};

class Reader {
 public:
  Reader(std::span<const std::byte> bytes, MessageTag tag) : bytes_(bytes) {
    if (get<std::uint32_t>() != kFormat || get<std::uint32_t>() != kLayout) {
      throw MessageError("message from a rank running another ctrlsweep build (format or number sizes differ)");
    }
    if (get<std::int32_t>() != static_cast<std::int32_t>(tag)) throw MessageError("message body does not match its tag");
  }
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    return value;
  }
  // A count of items of `item_size` bytes each, checked against what is left.
  std::size_t get_count(std::size_t item_size) {
    const auto count = get<std::uint64_t>();
    if (item_size > 0 && count > (bytes_.size() - offset_) / item_size) throw MessageError("message truncated");
    return static_cast<std::size_t>(count);
  }
  std::string get_text() {
    const std::size_t size = get_count(1);
    std::string text(reinterpret_cast<const char*>(bytes_.data() + offset_), size);
    offset_ += size;
    return text;
  }
  std::vector<double> get_doubles() {
    const std::size_t size = get_count(sizeof(double));
    std::vector<double> values(size);
    if (size > 0) std::memcpy(values.data(), bytes_.data() + offset_, size * sizeof(double));
    offset_ += size * sizeof(double);
    return values;
  }
  void finish() const {
    if (offset_ != bytes_.size()) throw MessageError("message has bytes after its end");
  }

 private:
  void need(std::size_t n) const {
    if (n > bytes_.size() - offset_) throw MessageError("message truncated");
  }
  std::span<const std::byte> bytes_;
  std::size_t offset_ = 0;
};

void put_cell(Writer& w, const Cell& cell) {
  w.put(static_cast<std::uint8_t>(cell.index()));
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>) w.put_text(v);
        else if constexpr (!std::is_same_v<T, std::monostate>) w.put(v);
      },
      cell);
}

Cell get_cell(Reader& r) {
  switch (r.get<std::uint8_t>()) {
    case 0: return std::monostate{};
    case 1: return r.get<double>();
    case 2: return r.get<long long>();
    case 3: return r.get_text();
    default: throw MessageError("message holds a result cell of unknown type");
  }
}

}  // namespace

std::vector<std::byte> encode(const Hello& m) {
  Writer w(MessageTag::kHello);
  w.put_text(m.host);
  w.put(static_cast<std::int32_t>(m.threads));
  w.put_text(m.spec_hash);
  w.put_text(m.engine_version);
  return w.take();
}

std::vector<std::byte> encode(const Work& m) {
  Writer w(MessageTag::kWork);
  w.put(static_cast<std::uint64_t>(m.indices.size()));
  for (const std::int64_t index : m.indices) w.put(index);
  return w.take();
}

// An upper bound on the encoded size of a point.
std::size_t encoded_size_bound(const storage::StoredPoint& p) {
  std::size_t size = 128 + p.key.size() + p.method.size() + p.params_json.size() + p.outcome.status.size() +
                     p.outcome.message.size();
  for (const Cell& cell : p.outcome.cells) {
    size += 9 + (std::holds_alternative<std::string>(cell) ? 8 + std::get<std::string>(cell).size() : 0);
  }
  for (const std::string& signal : p.outcome.trace.signals) size += 8 + signal.size();
  for (const std::vector<double>& sample : p.outcome.trace.samples) size += 8 + sample.size() * sizeof(double);
  return size;
}

std::vector<std::byte> encode(const Results& m) {
  std::size_t expected = 64;
  for (const storage::StoredPoint& p : m.points) expected += encoded_size_bound(p);
  Writer w(MessageTag::kResults, expected);
  w.put(static_cast<std::uint8_t>(m.final ? 1 : 0));
  w.put(static_cast<std::uint64_t>(m.points.size()));
  for (const storage::StoredPoint& p : m.points) {
    w.put(static_cast<std::int64_t>(p.index));
    w.put_text(p.key);
    w.put_text(p.method);
    w.put_text(p.params_json);
    w.put(p.wall_seconds);
    const PointOutcome& o = p.outcome;
    w.put_text(o.status);
    w.put_text(o.message);
    w.put(static_cast<std::int64_t>(o.steps));
    w.put(static_cast<std::int64_t>(o.rhs_evaluations));
    w.put(static_cast<std::uint64_t>(o.cells.size()));
    for (const Cell& cell : o.cells) put_cell(w, cell);
    w.put(static_cast<std::uint64_t>(o.trace.signals.size()));
    for (const std::string& signal : o.trace.signals) w.put_text(signal);
    w.put(static_cast<std::uint64_t>(o.trace.samples.size()));
    for (const std::vector<double>& sample : o.trace.samples) w.put_doubles(sample);
  }
  return w.take();
}

std::vector<std::byte> encode(const Stop& m) {
  Writer w(MessageTag::kStop);
  w.put(static_cast<std::int32_t>(m.exit_code));
  return w.take();
}

Hello decode_hello(std::span<const std::byte> bytes) {
  Reader r(bytes, MessageTag::kHello);
  Hello m;
  m.host = r.get_text();
  m.threads = r.get<std::int32_t>();
  m.spec_hash = r.get_text();
  m.engine_version = r.get_text();
  r.finish();
  if (m.threads < 1) throw MessageError(fmt::format("hello message with {} threads", m.threads));
  return m;
}

Work decode_work(std::span<const std::byte> bytes) {
  Reader r(bytes, MessageTag::kWork);
  Work m;
  m.indices.resize(r.get_count(sizeof(std::int64_t)));
  for (std::int64_t& index : m.indices) index = r.get<std::int64_t>();
  r.finish();
  return m;
}

Results decode_results(std::span<const std::byte> bytes) {
  Reader r(bytes, MessageTag::kResults);
  Results m;
  m.final = r.get<std::uint8_t>() != 0;
  // Every point takes well over 8 bytes: a bound on the count before anything is allocated.
  m.points.resize(r.get_count(8));
  for (storage::StoredPoint& p : m.points) {
    p.index = r.get<std::int64_t>();
    p.key = r.get_text();
    p.method = r.get_text();
    p.params_json = r.get_text();
    p.wall_seconds = r.get<double>();
    PointOutcome& o = p.outcome;
    o.status = r.get_text();
    o.message = r.get_text();
    o.steps = static_cast<long>(r.get<std::int64_t>());
    o.rhs_evaluations = static_cast<long>(r.get<std::int64_t>());
    o.cells.resize(r.get_count(1));
    for (Cell& cell : o.cells) cell = get_cell(r);
    o.trace.signals.resize(r.get_count(8));
    for (std::string& signal : o.trace.signals) signal = r.get_text();
    o.trace.samples.resize(r.get_count(8));
    for (std::vector<double>& sample : o.trace.samples) {
      sample = r.get_doubles();
      if (sample.size() != o.trace.signals.size() + 1) throw MessageError("trace sample of the wrong width");
    }
  }
  r.finish();
  return m;
}

Stop decode_stop(std::span<const std::byte> bytes) {
  Reader r(bytes, MessageTag::kStop);
  Stop m;
  m.exit_code = r.get<std::int32_t>();
  r.finish();
  return m;
}

}  // namespace ctrlsweep::distributed
