// Reading a field of a JSON object with its type checked, for the small records capfit reads back
// (data/fit_shard.h, data/fit_options_json.h): false with a message naming the key, instead of
// nlohmann's exception, for a missing, null or ill-typed field.
#ifndef CAPFIT_DATA_JSON_FIELD_H_
#define CAPFIT_DATA_JSON_FIELD_H_

#include <nlohmann/json.hpp>
#include <string>

namespace capfit {

// j[key] as a T; false with *error naming the key when it is missing or of another type.
template <class T>
inline bool Field(const nlohmann::json& j, const char* key, T* value, std::string* error) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) {
    *error = std::string("'") + key + "' missing";
    return false;
  }
  try {
    *value = it->get<T>();
  } catch (const nlohmann::json::exception&) {
    *error = std::string("'") + key + "' is not of the expected type";
    return false;
  }
  return true;
}

}  // namespace capfit

#endif  // CAPFIT_DATA_JSON_FIELD_H_
