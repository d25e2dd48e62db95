#pragma once
/// A correct ToUnicode CMap for libharu's UTF-8 fonts, so that PDF readers extract the text
/// and open the file without warnings.
///
/// libharu 2.3 writes text in a font of its UTF-8 encoder as 2-byte codes equal to the
/// characters' Unicode code points (UCS-2, Identity-H), and gives the font as "ToUnicode"
/// the encoding CMap itself: a `begincidrange` CMap, which a ToUnicode CMap may not use (only
/// bfchar/bfrange), so poppler warns "Invalid 'begincidrange' operator in ToUnicode CMap"
/// on every page. fixUtf8ToUnicode replaces that stream's contents with the identity
/// mapping from those codes to Unicode written as bfrange entries. hpdf headers stay in the
/// .cpp: the font is passed as void*.
#include <string>

namespace skinbot::report {

/// The ToUnicode CMap text mapping every 2-byte code to the Unicode character of the same
/// value (UCS-2 → UTF-16BE identity): one bfrange per high byte <XX00> <XXFF> <XX00>, the
/// surrogate block D800-DFFF left out (no character), at most 100 entries per
/// beginbfrange block (PDF 32000-1, 9.10.3).
std::string identityUcs2ToUnicodeCMap();

/// Replaces the ToUnicode CMap of `font` (an HPDF_Font returned by HPDF_GetFont(doc, name,
/// "UTF-8")) with identityUcs2ToUnicodeCMap(), compressed like the font's other streams.
/// Throws Error(kInternal) when the font has no ToUnicode stream (a libharu other than 2.3's
/// UTF-8 font); the caller checks libharu's error state afterwards (see PdfDocument).
void fixUtf8ToUnicode(void* font);

}  // namespace skinbot::report
