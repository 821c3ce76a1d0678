<?xml version="1.0" encoding="UTF-8"?>
<!--
  SubTrees shared by the two SHAPES behaviours, as the paper describes them (Cooper &
  Lemaignan, PAL Robotics). Included by ../idle.xml and ../look_for_user.xml.
  The corrected version is ../../subtrees/shapes_common.xml.
-->
<root BTCPP_format="4">

  <!--
    "the robot tries to detect a face (ShapesFaceConditional node), but if none is
    detected after a specific time (Delay decorator node), the right branch will return
    FAILURE, together with the left branch (no face detected, resulting in another
    FAILURE)."
    The left branch itself fails when no face is seen, so it is the bare condition.
  -->
  <BehaviorTree ID="WatchForFace">
    <ShapesFaceConditional name="FaceDetected"/>
  </BehaviorTree>

  <!--
    "Face is recognised, where ShapesFaceIdentifConditional returns SUCCESS, so the robot
    displays the SHAPES Apps Menu to the user"
  -->
  <BehaviorTree ID="RecogniseFace">
    <ShapesFaceIdentifConditional name="FaceRecognised" username="{username}"/>
  </BehaviorTree>

  <!--
    "No face is recognised after 5 seconds, in such case the robot displays the SHAPES
    login page so the user can authenticate using username and password login using the
    same GoToWebAction node."
  -->
  <BehaviorTree ID="LoginAfterTimeout">
    <Delay name="RecognitionTimeout" delay_msec="5000">
      <GoToWebAction name="ShowLoginPage" url="http://localhost/shapes/login"/>
    </Delay>
  </BehaviorTree>

  <!--
    "For this the InteractionStatusConditional Decorator node is checked continuously
    until it returns FAILURE, that is, no face, speech or touch-screen action is
    detected."
    ForceSuccess turns that normal end into SUCCESS, so that the look-for-user tree goes
    on to dock ("after alerting using speech") and the idle tree's Repeat starts again.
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
    <SubTree ID="LoginAfterTimeout"/>
    <SubTree ID="WaitForInteractionEnd"/>
  </TreeNodesModel>
</root>
