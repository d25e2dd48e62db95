#include "report/pdf/haru_to_unicode.h"

// libharu's object layer (dictionaries and streams): hpdf.h declares HPDF_Font as an opaque
// handle, these headers as the dictionary it is.
#include <hpdf_objects.h>
#include <hpdf_streams.h>

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "core/error.h"

namespace skinbot::report {
namespace {

/// True when `dict` has an entry `key` (of any type).
bool hasKey(HPDF_Dict dict, std::string_view key) {
  for (HPDF_UINT i = 0; i < dict->list->count; ++i) {
    const auto* e = static_cast<HPDF_DictElement>(HPDF_List_ItemAt(dict->list, i));
    if (key == e->key) return true;
  }
  return false;
}

}  // namespace

std::string identityUcs2ToUnicodeCMap() {
  std::string ranges[256];
  int n = 0;
  for (int hi = 0; hi < 256; ++hi) {
    if (hi >= 0xD8 && hi <= 0xDF) continue;  // UTF-16 surrogates: no character
    char line[40];
    std::snprintf(line, sizeof line, "<%02X00> <%02XFF> <%02X00>\n", hi, hi, hi);
    ranges[n++] = line;
  }
  std::string s =
      "/CIDInit /ProcSet findresource begin\n"
      "12 dict begin\n"
      "begincmap\n"
      "/CIDSystemInfo << /Registry (Adobe) /Ordering (UCS) /Supplement 0 >> def\n"
      "/CMapName /Adobe-Identity-UCS def\n"
      "/CMapType 2 def\n"
      "1 begincodespacerange\n"
      "<0000> <FFFF>\n"
      "endcodespacerange\n";
  for (int first = 0; first < n; first += 100) {
    const int count = std::min(100, n - first);
    s += std::to_string(count) + " beginbfrange\n";
    for (int k = first; k < first + count; ++k) s += ranges[k];
    s += "endbfrange\n";
  }
  s += "endcmap\n"
       "CMapName currentdict /CMap defineresource pop\n"
       "end\n"
       "end\n";
  return s;
}

void fixUtf8ToUnicode(void* font_handle) {
  auto font = static_cast<HPDF_Dict>(font_handle);
  auto cmap = static_cast<HPDF_Dict>(HPDF_Dict_GetItem(font, "ToUnicode", HPDF_OCLASS_DICT));
  if (!cmap || !cmap->stream)
    throwInternal(
        "libharu's UTF-8 font has no ToUnicode stream to correct (libharu 2.3 adds one; is "
        "another libharu version installed?)");
  HPDF_MemStream_FreeData(cmap->stream);
  if (HPDF_Stream_WriteStr(cmap->stream, identityUcs2ToUnicodeCMap().c_str()) != HPDF_OK)
    throwIo("libharu: cannot write the font's ToUnicode CMap (out of memory)");
  // The entries of the encoding CMap do not belong in a ToUnicode stream.
  for (const char* key : {"Type", "CMapName", "CIDSystemInfo", "WMode", "UseCMap"})
    if (hasKey(cmap, key)) HPDF_Dict_RemoveElement(cmap, key);
}

}  // namespace skinbot::report
