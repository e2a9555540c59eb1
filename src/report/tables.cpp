// The report's tables in other formats (`vpbench report --format tex|csv`):
// every Markdown table of report.md, under the heading it follows, as a
// LaTeX booktabs tabular or a CSV file.
#include <fmt/format.h>

#include <cctype>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "report/report_data.hpp"

namespace vp::report {

namespace {

struct MdTable {
  std::string title;                           // the last heading before it
  std::vector<std::vector<std::string>> rows;  // the header first; the |---| line dropped
  std::vector<char> align;                     // 'l' or 'r' per column
};

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t k = 1; k < line.size(); ++k) {
    if (line[k] != '|') {
      cur += line[k];
      continue;
    }
    const std::size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
    cells.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
    cur.clear();
  }
  return cells;
}

std::vector<MdTable> tables_of(const std::string& md) {
  std::vector<MdTable> out;
  std::istringstream in(md);
  std::string line, title;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) title = line.substr(line.find_first_not_of("# "));
    if (line.rfind("|", 0) != 0) {
      inside = false;
      continue;
    }
    if (!inside) out.push_back({title, {}, {}});
    inside = true;
    if (line.find("---") != std::string::npos && line.find_first_not_of("|-: ") == std::string::npos) {
      for (const auto& c : cells_of(line)) out.back().align.push_back(c.back() == ':' ? 'r' : 'l');
      continue;
    }
    out.back().rows.push_back(cells_of(line));
  }
  return out;
}

// Markdown emphasis and the symbols the report uses, in LaTeX; the rest
// escaped.
std::string tex_text(const std::string& s) {
  static const std::vector<std::pair<std::string, std::string>> symbols = {
      {"±", "$\\pm$"}, {"≥", "$\\geq$"}, {"×", "$\\times$"}, {"→", "$\\to$"}, {"Σ", "$\\Sigma$"}, {"λ", "$\\lambda$"}};
  std::string out;
  bool bold = false, italic = false;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.compare(k, 2, "**") == 0) {
      out += bold ? "}" : "\\textbf{";
      bold = !bold;
      ++k;
      continue;
    }
    if (s[k] == '*') {
      out += italic ? "}" : "\\emph{";
      italic = !italic;
      continue;
    }
    bool symbol = false;
    for (const auto& [from, to] : symbols)
      if (s.compare(k, from.size(), from) == 0) {
        out += to;
        k += from.size() - 1;
        symbol = true;
        break;
      }
    if (symbol) continue;
    const char c = s[k];
    if (c == '&' || c == '%' || c == '$' || c == '#' || c == '_' || c == '{' || c == '}')
      out += std::string("\\") + c;
    else if (c == '~' || c == '^' || c == '\\')
      out += fmt::format("\\char{}{{}}", static_cast<int>(c));
    else if (c != '`')
      out += c;
  }
  return out + (italic ? "}" : "") + (bold ? "}" : "");
}

}  // namespace

std::string tables_tex(const std::string& md) {
  std::string tex =
      "% vpbench report tables (booktabs): \\usepackage{booktabs} in the preamble, then \\input this file.\n";
  for (const MdTable& t : tables_of(md)) {
    if (t.rows.empty()) continue;
    std::string spec;
    for (std::size_t k = 0; k < t.rows[0].size(); ++k) spec += k < t.align.size() ? t.align[k] : 'l';
    tex += fmt::format("\n\\begin{{table}}[ht]\n\\centering\n\\caption{{{}}}\n\\begin{{tabular}}{{{}}}\n\\toprule\n",
                       tex_text(t.title), spec);
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      std::string line;
      for (std::size_t k = 0; k < t.rows[r].size(); ++k) {
        if (k) line += " & ";
        line += tex_text(t.rows[r][k]);
      }
      tex += line + " \\\\\n" + (r == 0 ? "\\midrule\n" : "");
    }
    tex += "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  }
  return tex;
}

std::vector<std::pair<std::string, std::string>> tables_csv(const std::string& md) {
  std::vector<std::pair<std::string, std::string>> files;
  int n = 0;
  for (const MdTable& t : tables_of(md)) {
    if (t.rows.empty()) continue;
    std::string name = fmt::format("tables/{:02d}-", ++n);
    for (char c : t.title) {
      if (std::isalnum(static_cast<unsigned char>(c)))
        name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      else if (name.back() != '-')
        name += '-';
      if (name.size() > 60) break;
    }
    while (name.back() == '-') name.pop_back();
    std::string csv;
    for (const auto& row : t.rows) {
      std::string line;
      for (std::size_t k = 0; k < row.size(); ++k) {
        if (k) line += ',';
        line += csv_field(row[k]);
      }
      csv += line + "\n";
    }
    files.emplace_back(name + ".csv", csv);
  }
  return files;
}

}  // namespace vp::report
