#include "workflow_file.hpp"

#include "common/error.hpp"

#include <fstream>
#include <sstream>

namespace mush::driver {

namespace {
std::string trim(const std::string& s) {
    auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos)
        return "";
    auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}
} // namespace

void apply_workflow_key(WorkflowFile& wf, const std::string& key, const std::string& value,
                        const std::string& where) {
    if (key == "kind")
        wf.kind = value;
    else if (key == "description")
        wf.description = value;
    else if (key == "stages") {
        wf.stages.clear();
        std::stringstream list(value);
        std::string item;
        while (std::getline(list, item, ','))
            if (!trim(item).empty())
                wf.stages.push_back(trim(item));
    } else if (key == "lattice_margin") {
        try {
            wf.lattice_margin_m = std::stod(value);
        } catch (const std::exception&) {
            wf.lattice_margin_m = -1;
        }
        if (!(wf.lattice_margin_m >= 0 && wf.lattice_margin_m < 1))
            throw InputError(where + ": workflow.lattice_margin = '" + value +
                             "' must be a length in m, 0 <= margin < 1");
    } else
        throw InputError(where + ": unknown key 'workflow." + key +
                         "' (allowed: kind, description, stages, lattice_margin)");
}

WorkflowFile read_workflow(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read workflow file '" + path + "'");
    WorkflowFile wf;
    wf.path = path;
    std::string line, section;
    std::ostringstream body;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        std::string t = trim(line);
        if (!t.empty() && t.front() == '[') {
            if (t.back() != ']')
                throw InputError("file '" + path + "' line " + std::to_string(lineno) +
                                 ": malformed section header '" + t + "'");
            section = trim(t.substr(1, t.size() - 2));
        }
        if (section != "workflow") {
            body << line << "\n";
            continue;
        }
        auto hash = t.find('#');
        if (hash != std::string::npos)
            t = trim(t.substr(0, hash));
        if (t.empty() || t.front() == '[')
            continue;
        auto eq = t.find('=');
        if (eq == std::string::npos)
            throw InputError("file '" + path + "' line " + std::to_string(lineno) +
                             ": expected key = value in [workflow]");
        apply_workflow_key(wf, trim(t.substr(0, eq)), trim(t.substr(eq + 1)),
                           "file '" + path + "'");
    }
    if (wf.kind.empty())
        throw InputError("file '" + path + "': missing [workflow] kind (e.g. kind = coupled)");
    wf.body = body.str();
    return wf;
}

} // namespace mush::driver
