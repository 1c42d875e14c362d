// TOML text for key tables (toml++): the reader and writer every
// configuration file goes through (the engine's, the simulator's [sim], the
// session log's copy), and the configuration reference generated from a table.
#pragma once

#include <string>

#include "engine/model/key_table.hpp"

namespace vantage {

// Sets the table's fields from TOML text. Every key is optional; a section or
// key the table lacks, a value of the wrong type or out of its range throws
// ConfigError "source:line: key section.name ..." naming the value. The
// fields keep what they held for keys the text does not give.
void read_toml(const std::string& text, const std::string& source, const KeyTable& table);

// The table's fields as TOML, one section after another in table order, each
// key with a comment giving its meaning and its allowed values.
std::string write_toml(const KeyTable& table);

// The configuration reference as Markdown: a table per section with every
// key, its default (the field's current value), its allowed values and its
// meaning.
std::string write_reference(const KeyTable& table);

}  // namespace vantage
