// JSON for the records of records.hpp, as visitors over their field lists:
// to_json writes every field, from_json reads every field strictly. A field
// that is missing or of another type reads as absent (NaN, "", false, an
// empty list) and is named in the problems, never read by guesswork.
// Header-only, like records.hpp.
#pragma once

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

namespace hst::record {

using Json = nlohmann::ordered_json;

namespace detail {

struct NoFields {
  template <typename Value>
  void field(const char*, Value&) {}
};
template <typename T>
concept HasFields = requires(T& record, NoFields& visitor) {
  record.visit_fields(visitor);
};

struct JsonWriter {
  Json& out;

  template <typename Value>
  void field(const char* key, const Value& value) {
    out[key] = write(value);
  }
  template <typename Value>
  static Json write(const Value& value) {
    if constexpr (HasFields<Value>) {
      Json object = Json::object();
      JsonWriter writer{object};
      Value copy = value;  // visit_fields hands out references
      copy.visit_fields(writer);
      return object;
    } else if constexpr (requires { value.begin(); } && !std::is_same_v<Value, std::string>) {
      Json array = Json::array();
      for (const auto& element : value) array.push_back(write(element));
      return array;
    } else if constexpr (std::is_floating_point_v<Value>) {
      return std::isfinite(value) ? Json(value) : Json(nullptr);  // JSON has no NaN or inf
    } else {
      return Json(value);
    }
  }
};

// Nested records flattened into one object, their names joined by "_":
// a row of a CSV file.
struct FlatJsonWriter {
  Json& out;
  std::string prefix;

  template <typename Value>
  void field(const char* key, const Value& value) {
    if constexpr (HasFields<Value>) {
      Value copy = value;
      FlatJsonWriter nested{out, prefix + key + "_"};
      copy.visit_fields(nested);
    } else {
      out[prefix + key] = JsonWriter::write(value);
    }
  }
};

struct JsonReader {
  const Json& in;
  std::string path;  // of `in`, "" at the top
  std::vector<std::string>& problems;

  template <typename Value>
  void field(const char* key, Value& value) {
    const std::string where = path.empty() ? key : path + "." + key;
    const auto it = in.find(key);
    if (it == in.end()) {
      problems.push_back(where + " is missing");
      value = absent<Value>();
    } else {
      read(*it, where, value);
    }
  }
  // NaN for a number, "" for text, and a record with every field absent.
  template <typename Value>
  static Value absent() {
    Value value{};
    if constexpr (std::is_floating_point_v<Value>) {
      value = std::numeric_limits<Value>::quiet_NaN();
    } else if constexpr (HasFields<Value>) {
      Absent each;
      value.visit_fields(each);
    }
    return value;
  }
  struct Absent {
    template <typename Value>
    void field(const char*, Value& value) {
      value = absent<Value>();
    }
  };
  template <typename Value>
  void read(const Json& j, const std::string& where, Value& value) {
    const auto fail = [&](const char* expected) {
      problems.push_back((where.empty() ? std::string("the record") : where) + " is not " +
                         expected);
      value = absent<Value>();
    };
    if constexpr (HasFields<Value>) {
      if (!j.is_object()) return fail("an object");
      value = Value{};
      JsonReader reader{j, where, problems};
      value.visit_fields(reader);
    } else if constexpr (std::is_same_v<Value, std::string>) {
      if (!j.is_string()) return fail("text");
      value = j.get<std::string>();
    } else if constexpr (std::is_same_v<Value, bool>) {
      if (!j.is_boolean()) return fail("true or false");
      value = j.get<bool>();
    } else if constexpr (std::is_integral_v<Value>) {
      if (!j.is_number_integer()) return fail("an integer");
      value = j.get<Value>();
    } else if constexpr (std::is_floating_point_v<Value>) {
      if (j.is_null()) {  // how the writer stores NaN and inf
        value = absent<Value>();
      } else if (!j.is_number()) {
        return fail("a number");
      } else {
        value = j.get<Value>();
      }
    } else {  // a list
      if (!j.is_array()) return fail("a list");
      value.clear();
      for (std::size_t i = 0; i < j.size(); ++i) {
        read(j[i], where + "[" + std::to_string(i) + "]", value.emplace_back());
      }
    }
  }
};

}  // namespace detail

template <detail::HasFields Record>
Json to_json(const Record& record) {
  return detail::JsonWriter::write(record);
}

// A record with every field absent: NaN, "", 0, false, empty lists.
template <detail::HasFields Record>
Record absent() {
  return detail::JsonReader::absent<Record>();
}

// The record as one flat object ("estimation_rms_error_alpha_M"): a CSV row.
template <detail::HasFields Record>
Json to_flat_json(const Record& record) {
  Json out = Json::object();
  detail::FlatJsonWriter writer{out, ""};
  Record copy = record;  // visit_fields hands out references
  copy.visit_fields(writer);
  return out;
}

// The record in `j`; each field that is not there as written is absent and
// named in `problems` ("memory.peak_stack_bytes is missing").
template <detail::HasFields Record>
Record from_json(const Json& j, std::vector<std::string>& problems) {
  Record record{};
  detail::JsonReader reader{j, "", problems};
  reader.read(j, "", record);
  return record;
}

}  // namespace hst::record
