#!/usr/bin/env python3
"""The declared module graph is the code's.

Reads the modules and their DEPENDS from framework/CMakeLists.txt (granum_module(...)) and every #include
"granum/..." of each module's sources (framework/src/MODULE/) and public headers (framework/include/granum/MODULE/;
the core also owns the top-level headers and api/, config/, registry/; the engine owns kernels/). Fails when a
module includes a header of a module it does not depend on (directly or through its dependencies), or declares a
dependency it needs for nothing: neither a header of that module nor one reachable only through it, or when a
module includes another module's private headers (framework/src/OTHER/...).
    module_graph.py REPOSITORY_ROOT
"""
import re,glob,os,sys
root=sys.argv[1] if len(sys.argv)>1 else '.'
cm=open(f'{root}/framework/CMakeLists.txt').read()
decl={}
for m in re.finditer(r'granum_module\((\w+)(?: DEPENDS ([^)]*))?\)',cm):
    deps=[d[len('granum_'):] for d in (m.group(2) or '').split() if d.startswith('granum_')]
    decl[m.group(1)]=deps
owner={'api':'core','config':'core','registry':'core','kernels':'engine'}
def module_of_include(path):
    parts=path.split('/')
    if len(parts)==1: return 'core'
    return owner.get(parts[0],parts[0])
inc=re.compile(r'#include\s+"granum/([^"]+)"')
uses={m:set() for m in decl}
where={}
for m in decl:
    files=glob.glob(f'{root}/framework/src/{m}/**/*.[ch]pp',recursive=True)
    hdirs=[d for d,o in list(owner.items())+[(m,m)] if (o==m)] if m!='core' else ['core','api','config','registry']
    for d in hdirs: files+=glob.glob(f'{root}/framework/include/granum/{d}/*.hpp')
    if m=='core': files+=glob.glob(f'{root}/framework/include/granum/*.hpp')
    for f in files:
        for x in inc.finditer(open(f).read()):
            t=module_of_include(x.group(1))
            if t!=m:
                uses[m].add(t); where.setdefault((m,t),f.replace(root+'/','')+': granum/'+x.group(1))
def closure(m,seen=None):
    seen=seen or set()
    for d in decl.get(m,[]):
        if d not in seen: seen.add(d); closure(d,seen)
    return seen
bad=0
# A module's private headers (framework/src/MODULE/*.hpp) are its own: no other module includes them.
private=re.compile(r'#include\s+"([a-z_]+)/[^"]+\.hpp"')
srcdirs={d for d in os.listdir(f'{root}/framework/src') if os.path.isdir(f'{root}/framework/src/{d}')}
for m in decl:
    for f in glob.glob(f'{root}/framework/src/{m}/**/*.[ch]pp',recursive=True):
        for x in private.finditer(open(f).read()):
            if x.group(1) in srcdirs and x.group(1) != m:
                print(f'{m} includes a private header of {x.group(1)}: {f.replace(root + "/", "")}: {x.group(0)}'); bad+=1
for m in decl:
    c=closure(m)
    for t in sorted(uses[m]-c):
        print(f'{m} uses {t} without declaring it: {where[(m,t)]}'); bad+=1
    for d in decl[m]:
        # a declared arrow is used if the module includes d or something only reachable through d
        if d in uses[m]: continue  # used directly
        others=set()
        for e in decl[m]:
            if e != d: others |= closure(e) | {e}
        if not (uses[m] - others) & (closure(d) | {d}): print(f'{m} declares {d}, which nothing of {m} needs'); bad+=1
print('module graph:', 'consistent' if bad==0 else f'{bad} problems')
sys.exit(1 if bad else 0)
