<?xml version="1.0" encoding="UTF-8"?>
<!--
  SubTrees shared by the two SHAPES behaviours of the ARI robot (Cooper & Lemaignan,
  "Towards using Behaviour Trees for long-term social robot behaviour", PAL Robotics):
  watching for a face, recognising it within 5 s, and waiting for the end of an
  interaction. Included by ../idle.xml and ../look_for_user.xml.

  This is the corrected version. The paper's version is ../paper/subtrees/shapes_common.xml;
  docs/example-shapes.md explains what changed and why.
-->
<root BTCPP_format="4">

  <!--
    "the robot tries to detect a face (ShapesFaceConditional node), but if none is
    detected after a specific time (Delay decorator node) ..."
    Keeps looking, one check per tick, until a face is seen; the caller's Parallel ends
    the search (a timeout in the idle tree, the last POI in the look-for-user tree).
    The paper's bare condition is checked once only: a Parallel never re-ticks a child
    that has completed (BT.CPP 4.8.2 src/controls/parallel_node.cpp), so a face that
    appears one tick later is never seen.
  -->
  <BehaviorTree ID="WatchForFace">
    <RetryUntilSuccessful name="KeepLookingForFace" num_attempts="-1">
      <ShapesFaceConditional name="FaceDetected"/>
    </RetryUntilSuccessful>
  </BehaviorTree>

  <!--
    "ShapesFaceIdentifConditional: checks the topic /facerecognised, of type Boolean, and
    outputs a String that is stored as username, name of the identified person, in the
    Blackboard of the tree"
    "No face is recognised after 5 seconds, in such case the robot displays the SHAPES
    login page"
    Tries every tick (for the same reason as WatchForFace) for at most 5 s: SUCCESS with
    `username` set, or FAILURE after 5 s; the caller then shows its page. In the paper
    the login page is the Delay's child, inside the Parallel: the timer keeps running
    while the recognised branch goes on (saying the reminder), and can fire in the
    middle of it, showing the login page over the reminder and halting the speech.
  -->
  <BehaviorTree ID="RecogniseFace">
    <Parallel name="RecogniseWithin5s" success_count="1" failure_count="1">
      <RetryUntilSuccessful name="KeepTryingToRecognise" num_attempts="-1">
        <ShapesFaceIdentifConditional name="FaceRecognised" username="{username}"/>
      </RetryUntilSuccessful>
      <Delay name="RecognitionTimeout" delay_msec="5000">
        <AlwaysFailure name="NotRecognisedInTime"/>
      </Delay>
    </Parallel>
  </BehaviorTree>

  <!--
    "For this the InteractionStatusConditional Decorator node is checked continuously
    until it returns FAILURE, that is, no face, speech or touch-screen action is
    detected."
    KeepRunningUntilFailure checks the condition every tick and fails when it fails;
    ForceSuccess turns that normal end into SUCCESS, so that the look-for-user tree goes
    on to dock and the idle tree's Repeat starts its next cycle ("The behaviour then ends
    by going back to sleep and starting from the beginning").
  -->
  <BehaviorTree ID="WaitForInteractionEnd">
    <ForceSuccess name="InteractionEnded">
      <KeepRunningUntilFailure name="WhileInteracting">
        <InteractionStatusConditional name="StillInteracting"/>
      </KeepRunningUntilFailure>
    </ForceSuccess>
  </BehaviorTree>

  <TreeNodesModel>
    <Condition ID="ShapesFaceConditional"/>
    <Condition ID="ShapesFaceIdentifConditional">
      <output_port name="username" type="std::string">name of the recognised person (topic /facerecognised)</output_port>
    </Condition>
    <Condition ID="InteractionStatusConditional"/>
    <Action ID="GoToWebAction">
      <input_port name="url" type="std::string">web page to show on the touch screen (published on /web/goto)</input_port>
    </Action>
    <SubTree ID="WatchForFace"/>
    <SubTree ID="RecogniseFace">
      <output_port name="username" type="std::string">name of the recognised person</output_port>
    </SubTree>
    <SubTree ID="WaitForInteractionEnd"/>
  </TreeNodesModel>
</root>
