#pragma once
// The study's own records (forage reproduce --out DIR), read back as text:
// DIR/stages.csv and DIR/sessions.csv (rows the report's tables are made of,
// ending with a rows hash) and DIR/reproduce.yaml (the study's settings).
// Kept apart from the study, on core only, so the fuzz build (tools/fuzz.sh)
// reaches these readers too.
#include <string>
#include <vector>

namespace forage::experiments {

inline constexpr const char* kStagesHeader = "stage,wall_seconds";
inline constexpr const char* kSessionsHeader = "started_utc,forage,commit,scope,first_stage,first_stage_state";

// The data rows of `text` (a record file at `source` with `header`; no
// quoting, no comma in a cell), split into cells and checked: only forage
// writes them, so a rows hash that does not match, another header, a row of
// another width or a cell a report table cannot hold (not printable, or a
// '|') is an InputError with the file and line. A file of an older forage (no
// rows hash) is read if every cell passes.
std::vector<std::vector<std::string>> parse_record_rows(const std::string& text, const std::string& source,
                                                        const std::string& header);

// `text` (DIR/reproduce.yaml at `source`) when it is comment lines and `key:
// value` lines of printable characters; an InputError with the line
// otherwise (its bytes would be echoed as settings).
const std::string& check_study_settings(const std::string& text, const std::string& source);

}  // namespace forage::experiments
