// The owner of a temporary or claim file: "PID@HOST". Temporary names carry it, so that
// processes on several machines writing into one shared folder (NFS, a cluster's scratch
// space) never choose the same name (in containers and on many nodes, process ids repeat), and
// a leftover is removed only by a process of its own host, the only one that can tell whether
// its owner still runs.
#pragma once

#include <string>
#include <string_view>

namespace thicket::core {

// This machine's name as tags write it: the host name with every character outside
// [A-Za-z0-9._-] replaced by '_' ("localhost" when it has none).
const std::string& host_name();

// This process: "<pid>@<host_name()>".
std::string process_tag();

// Whether the owner of `tag` ("PID@HOST", or a bare "PID", read as this host's) is known to
// be gone: it names this host and no process of that id runs. A tag of another host, or one
// that does not parse, is never known to be gone.
bool tag_owner_gone(std::string_view tag);

}  // namespace thicket::core
