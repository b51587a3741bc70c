/*
 * LD_PRELOAD shim for ParaView 5.11 / VTK 9.2 on updated Debian 12.
 *
 * Debian's expat 2.5.0-1+deb12u2 and later (like expat >= 2.6) defer the parsing of
 * large tokens ("reparse deferral"). VTK 9.2's XML readers feed expat up to the start
 * of appended binary data and expect every element before it to have been seen; with
 * deferral they are not, and every .vtu/.vts/.vti with appended data fails ("junk after
 * document element", "not well-formed"), in files and in ParaView's parallel data
 * transfers alike (they marshal datasets as XML). HexVolume's own reader turns the
 * deferral off for its parsers; ParaView's readers cannot be reached that way, so this
 * library wraps the parser constructors and turns it off for every parser. Where the
 * running expat has no XML_SetReparseDeferralEnabled (older expat), it does nothing.
 *
 * No expat headers are needed: parsers are opaque pointers here.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stddef.h>

typedef void* Parser;
typedef unsigned char Bool;

/*
 * expat's own definition of `name`: the next one in the global scope, or, for a
 * library loaded with RTLD_LOCAL that brought expat along (Mesa's drivers do, for
 * their configuration files), expat itself opened by name.
 */
static void* Real(const char* name)
{
  void* f = dlsym(RTLD_NEXT, name);
  if (!f)
  {
    static void* expat = NULL;
    if (!expat)
    {
      expat = dlopen("libexpat.so.1", RTLD_NOW | RTLD_LOCAL);
    }
    f = expat ? dlsym(expat, name) : NULL;
  }
  return f;
}

static void DisableReparseDeferral(Parser parser)
{
  static Bool (*setDeferral)(Parser, Bool) = NULL;
  static int looked = 0;
  if (!looked)
  {
    *(void**)(&setDeferral) = Real("XML_SetReparseDeferralEnabled");
    looked = 1;
  }
  if (parser && setDeferral)
  {
    setDeferral(parser, 0);
  }
}

typedef Parser (*CreateFunction)(const char*);
typedef Parser (*CreateNSFunction)(const char*, char);
typedef Parser (*CreateMMFunction)(const char*, const void*, const char*);
typedef Bool (*ResetFunction)(Parser, const char*);

/* expat's definition of `name`, looked up once. */
#define HEXVOLUME_REAL(name, type)                                                                 \
  static type real = NULL;                                                                         \
  if (!real)                                                                                       \
  {                                                                                                \
    *(void**)(&real) = Real(name);                                                                 \
  }

Parser XML_ParserCreate(const char* encoding)
{
  HEXVOLUME_REAL("XML_ParserCreate", CreateFunction)
  Parser parser = real ? real(encoding) : NULL;
  DisableReparseDeferral(parser);
  return parser;
}

Parser XML_ParserCreateNS(const char* encoding, char separator)
{
  HEXVOLUME_REAL("XML_ParserCreateNS", CreateNSFunction)
  Parser parser = real ? real(encoding, separator) : NULL;
  DisableReparseDeferral(parser);
  return parser;
}

Parser XML_ParserCreate_MM(const char* encoding, const void* memory, const char* separator)
{
  HEXVOLUME_REAL("XML_ParserCreate_MM", CreateMMFunction)
  Parser parser = real ? real(encoding, memory, separator) : NULL;
  DisableReparseDeferral(parser);
  return parser;
}

Bool XML_ParserReset(Parser parser, const char* encoding)
{
  HEXVOLUME_REAL("XML_ParserReset", ResetFunction)
  Bool ok = real ? real(parser, encoding) : 0;
  DisableReparseDeferral(parser);
  return ok;
}
