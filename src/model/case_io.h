// Loading, validating and saving cases. Every key is declared once in CaseSchema().
#pragma once

#include <toml++/toml.h>

#include <string>
#include <vector>

#include "base/schema.h"
#include "model/case.h"

namespace wt {

const Schema<Case>& CaseSchema();

// Reads a TOML file into a tree; one-line InputError for a missing, empty, binary or malformed
// file.
toml::table ReadTomlFile(const std::string& path);

// Applies "key=value" overrides (--set) to the tree, then decodes and validates it.
// Sets one case key in a tree, as --set does (a list element of a list the file leaves at its
// default gets the default list first).
void SetCaseValue(toml::table& doc, const std::string& path, const std::string& value_text,
                  const std::string& source = "--set");

Case CaseFromToml(toml::table doc, const std::string& source,
                  const std::vector<std::string>& overrides = {});
Case LoadCase(const std::string& path, const std::vector<std::string>& overrides = {});

// Cross-field checks (list lengths, ranges that depend on other keys, the wheel staying on the
// modelled rail, a time step that resolves the contact, a memory estimate). Throws InputError.
void ValidateCase(const Case& c, const std::string& source);

// The resolved case as TOML text (all keys), which loads back to the same Case.
std::string CaseToToml(const Case& c);

// Markdown listing of every key: docs/config-reference.md.
std::string ConfigReference();

// Estimated peak memory of a run (bytes), used to refuse cases that would exhaust memory.
double EstimateMemoryBytes(const Case& c);

}  // namespace wt
