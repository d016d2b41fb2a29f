<?xml version="1.0"?>
<!-- cppcheck (2.10) findings on src/ that are false positives, matched by symbol (not by line,
     so that edits do not invalidate them). Used by .ci/static.sh. Never suppress a real defect
     here: fix it or report it. -->
<suppressions>
  <!-- "work may be NULL: a local workspace is used": &local is an output buffer that every
       stage writes before it reads; cppcheck takes the address of an uninitialised struct
       for a read. -->
  <suppress><id>uninitvar</id><symbolName>&amp;local</symbolName></suppress>
  <!-- articulated.c add_to_parent: T is the output of joint_apply (row by row). -->
  <suppress><id>uninitvar</id><fileName>src/articulated.c</fileName><symbolName>T.m</symbolName></suppress>
  <!-- articulated.c solve6: d[k] and y[k] for k < j (resp. k < i) are set by the earlier
       iterations of the same loop. -->
  <suppress><id>uninitvar</id><fileName>src/articulated.c</fileName><symbolName>d</symbolName></suppress>
  <suppress><id>uninitvar</id><fileName>src/articulated.c</fileName><symbolName>y</symbolName></suppress>
  <!-- pose.c msd_chain_pose: A is filled by msd_joint_rotation, whose status is checked
       before m3_mul (vec.h) reads it (cppcheck follows the failing branch into the
       use). -->
  <suppress><id>uninitvar</id><fileName>src/vec.h</fileName><symbolName>B-&gt;m</symbolName></suppress>
  <!-- linalg.c msd_singular_values: s[i] for i < c are all set by the loop just above (c <= 6
       columns). -->
  <suppress><id>uninitvar</id><fileName>src/linalg.c</fileName><symbolName>s</symbolName></suppress>
  <!-- urdf/writer.c put_escaped: style only (the buffer could move into the branch that uses it);
       reported to the URDF owner, harmless. -->
  <suppress><id>variableScope</id><fileName>src/urdf/writer.c</fileName><symbolName>ref</symbolName></suppress>
</suppressions>
