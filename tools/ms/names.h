// FAT 8.3 names as the ERS-7 reads them: NAME of 1..8 and an optional .EXT
// of 1..3 characters, upper case, from A-Z 0-9 _ - (the set OPEN-R's own
// files use).
#pragma once

#include <string>

namespace hakobu::ms {

bool isName83(const std::string& name);
// Why `name` is not a good 8.3 name ("" when it is).
std::string name83Problem(const std::string& name);

}  // namespace hakobu::ms
